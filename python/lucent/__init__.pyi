# Type stubs for the lucent module (the extension lucent._lucent and the helpers in __init__.py).
from os import PathLike
from typing import Any, Literal, Mapping, Sequence

import numpy
import numpy.typing as npt

__version__: str
_Path = str | PathLike[str]

class Error(RuntimeError):
    code: str  # "invalid argument", "not found", "invalid format", ...
    exit_code: int
    path: str

class Volume:
    def __init__(
        self,
        array: npt.NDArray[Any],
        spacing: Sequence[float] = (1.0, 1.0, 1.0),
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        direction: Sequence[Sequence[float]] = ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
        modality: str = "",
    ) -> None: ...
    @property
    def array(self) -> npt.NDArray[Any]: ...
    @property
    def dims(self) -> tuple[int, int, int]: ...
    @property
    def spacing(self) -> tuple[float, float, float]: ...
    @property
    def origin(self) -> tuple[float, float, float]: ...
    @property
    def direction(self) -> npt.NDArray[numpy.float64]: ...
    @property
    def world_from_index(self) -> npt.NDArray[numpy.float64]: ...
    @property
    def modality(self) -> str: ...
    @property
    def dtype(self) -> numpy.dtype[Any]: ...
    @property
    def range(self) -> tuple[float, float]: ...

def open(path: _Path, **read_options: Any) -> Volume: ...
def write(volume: Volume, path: _Path) -> None: ...
def render(
    volume: Volume,
    *,
    preset: str = ...,
    tf: _Path | Mapping[str, Any] = ...,
    mode: Literal["composite", "mip", "minip", "average", "isosurface", "cinematic"] = ...,
    view: Literal["anterior", "posterior", "left", "right", "superior", "inferior"] = ...,
    size: tuple[int, int] = ...,
    scene: _Path | Mapping[str, Any] = ...,
    **options: Any,
) -> npt.NDArray[numpy.uint8]: ...
def slice(
    volume: Volume,
    plane: Literal["axial", "coronal", "sagittal"] = "axial",
    position: float | None = None,
    index: float | None = None,
    fraction: float | None = None,
    thickness: float = 0.0,
    slab_mode: Literal["mip", "minip", "mean"] = "mip",
    interpolation: Literal["nearest", "linear", "cubic"] = "linear",
    pixel_spacing: float = 0.0,
    window: tuple[float, float] | str | None = None,
    threads: int = 0,
) -> npt.NDArray[Any]: ...
def surface(
    volume: Volume,
    iso: float,
    smooth: int = 0,
    decimate: float = 1.0,
    largest: bool = False,
    threads: int = 0,
) -> tuple[npt.NDArray[numpy.float32], npt.NDArray[numpy.int32]]: ...
def to_png(image: npt.NDArray[numpy.uint8]) -> bytes: ...
def save_png(image: npt.NDArray[numpy.uint8], path: _Path) -> None: ...

class _Shown:
    image: npt.NDArray[numpy.uint8]
    def _repr_png_(self) -> bytes: ...

def show(image: npt.NDArray[numpy.uint8]) -> _Shown: ...
