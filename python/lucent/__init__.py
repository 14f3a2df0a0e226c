"""Lucent: read medical volumes (DICOM, NIfTI, NRRD, MetaImage, OME-Zarr, ...) into NumPy,
render them (ray casting, MIP, isosurfaces), reslice them and extract surfaces.

    import lucent
    ct = lucent.open("ct_folder")            # a Volume; ct.array is a (z, y, x) NumPy view
    image = lucent.render(ct, preset="ct-bone", view="left")   # (h, w, 4) uint8
    lucent.save_png(image, "ct.png")
"""

import builtins
import os
import struct
import tempfile
import zlib

from ._lucent import Error, Volume, __version__, open, render, slice, surface, write

__all__ = ["Error", "Volume", "__version__", "open", "render", "slice", "surface", "write",
           "to_png", "save_png", "show"]


def to_png(image):
    """PNG bytes of an (h, w, 4) or (h, w, 3) uint8 image, or an (h, w) uint8 grey one."""
    import numpy

    pixels = numpy.ascontiguousarray(image)
    if pixels.dtype != numpy.uint8 or pixels.ndim not in (2, 3):
        raise ValueError("to_png: expected an (h, w), (h, w, 3) or (h, w, 4) uint8 array")
    channels = 1 if pixels.ndim == 2 else pixels.shape[2]
    colour_type = {1: 0, 3: 2, 4: 6}.get(channels)
    if colour_type is None:
        raise ValueError("to_png: expected 1, 3 or 4 channels, not %d" % channels)
    height, width = pixels.shape[:2]
    rows = pixels.reshape(height, width * channels)
    raw = b"".join(b"\0" + rows[y].tobytes() for y in range(height))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
            chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def save_png(image, path):
    """Writes to_png(image) to path atomically (a temporary file renamed over it); refuses to
    replace anything that is not a regular file."""
    path = os.fspath(path)
    if os.path.lexists(path) and not os.path.isfile(path):
        raise Error("%s: exists and is not a regular file; not replaced" % path)
    data = to_png(image)
    folder = os.path.dirname(os.path.abspath(path))
    fd, temporary = tempfile.mkstemp(prefix=".lucent-", suffix=".png", dir=folder)
    try:
        with builtins.open(fd, "wb") as out:  # builtins: lucent.open reads volumes
            out.write(data)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


class _Shown:
    """What show() returns: Jupyter displays it through _repr_png_."""

    def __init__(self, image):
        self.image = image

    def _repr_png_(self):
        return to_png(self.image)


def show(image):
    """Displays an image (a render() or slice() result) inline in Jupyter."""
    return _Shown(image)
