"""lucent.render / slice / surface against the lucent CLI of the same build (byte for byte),
an analytic slice, the GIL released during work, scene dicts and bad options."""

import json
import struct
import threading

import numpy
import pytest

import lucent
from conftest import run_cli


def read_png(path):
    image = pytest.importorskip("PIL.Image", reason="python3-pil is not installed")
    with image.open(path) as png:
        return numpy.asarray(png.convert("RGBA") if png.mode != "L" else png)


def read_binary_stl(path):
    data = path.read_bytes()
    (count,) = struct.unpack_from("<I", data, 80)
    records = numpy.frombuffer(data, dtype=numpy.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)),
                                                        ("a", "<u2")]), count=count, offset=84)
    return records["v"]


@pytest.mark.parametrize("args, kwargs", [
    (["--preset", "ct-bone"], {"preset": "ct-bone"}),
    (["--preset", "ct-skin-bone", "--view", "left", "--size", "200x150"],
     {"preset": "ct-skin-bone", "view": "left", "size": (200, 150)}),
    (["--mode", "mip", "--azimuth", "30"], {"mode": "mip", "azimuth": 30}),
    (["--mode", "isosurface", "--iso", "300"], {"mode": "isosurface", "iso": 300}),
    (["--mode", "cinematic", "--spp", "2", "--size", "64x64", "--seed", "3", "--filter-noise"],
     {"mode": "cinematic", "spp": 2, "size": (64, 64), "seed": 3, "filter_noise": True}),
])
def test_render_matches_cli(cli, phantom, tmp_path, args, kwargs):
    out = tmp_path / "cli.png"
    run_cli(cli, "render", phantom, "-o", out, *args)
    image = lucent.render(lucent.open(phantom), **kwargs)
    numpy.testing.assert_array_equal(image, read_png(out))


def test_scene_dict_matches_cli_scene(cli, phantom, tmp_path):
    scene = tmp_path / "s.json"
    run_cli(cli, "render", phantom, "-o", tmp_path / "a.png", "--preset", "ct-bone",
            "--elevation", "20", "--save-scene", scene)
    from_dict = lucent.render(lucent.open(phantom), scene=json.loads(scene.read_text()))
    numpy.testing.assert_array_equal(from_dict, read_png(tmp_path / "a.png"))
    # Options given beside the scene apply on top of it.
    wider = lucent.render(lucent.open(phantom), scene=scene, size=(64, 32))
    assert wider.shape == (32, 64, 4)


def test_slice_is_the_voxels_for_an_axis_aligned_grid():
    rng = numpy.random.default_rng(3)
    values = rng.integers(-1000, 2000, size=(9, 11, 13)).astype(numpy.int16)
    volume = lucent.Volume(values, modality="CT")  # identity direction, 1 mm voxels
    # Radiological axial: image right = patient left (+x), rows anterior to posterior (+y).
    axial = lucent.slice(volume, "axial", index=4, interpolation="nearest")
    numpy.testing.assert_array_equal(axial, values[4].astype(numpy.float32))
    mip = lucent.slice(volume, "axial", index=4, thickness=100, interpolation="nearest")
    numpy.testing.assert_array_equal(mip, values.max(axis=0).astype(numpy.float32))
    windowed = lucent.slice(volume, "axial", index=4, window=(2000, 0), interpolation="nearest")
    assert windowed.dtype == numpy.uint8
    assert windowed[values[4] <= -1000].max(initial=0) == 0
    assert windowed[values[4] >= 1000].min(initial=255) == 255


def test_slice_matches_cli(cli, phantom, tmp_path):
    out = tmp_path / "c.png"
    run_cli(cli, "slice", phantom, "-o", out, "--plane", "coronal", "--wl-preset", "bone")
    numpy.testing.assert_array_equal(
        lucent.slice(lucent.open(phantom), "coronal", window="bone"), read_png(out))


def test_surface_matches_cli(cli, phantom, tmp_path):
    out = tmp_path / "s.stl"
    run_cli(cli, "surface", phantom, "--iso", "300", "-o", out)
    vertices, faces = lucent.surface(lucent.open(phantom), 300)
    assert vertices.dtype == numpy.float32 and faces.dtype == numpy.int32
    assert faces.shape[1] == 3 and faces.max() < len(vertices)
    numpy.testing.assert_array_equal(vertices[faces], read_binary_stl(out))


def test_work_releases_the_gil(phantom):
    volume = lucent.open(phantom)
    done = threading.Event()
    worker = threading.Thread(
        target=lambda: (lucent.render(volume, size=(1024, 1024), sample_distance=0.2,
                                      threads=1), done.set()))
    worker.start()
    spins = 0
    while not done.is_set():
        spins += 1  # runs only while the render has let go of the GIL
    worker.join()
    assert spins > 1000


def test_bad_options_are_refused(phantom):
    volume = lucent.open(phantom)
    with pytest.raises(ValueError, match="size"):
        lucent.render(volume, size=(0, 10))
    with pytest.raises(ValueError, match="size"):
        lucent.render(volume, size=(100000, 10))
    with pytest.raises(ValueError, match="finite"):
        lucent.render(volume, azimuth=float("nan"))
    with pytest.raises(ValueError, match="unknown mode 'mipp'"):
        lucent.render(volume, mode="mipp")
    with pytest.raises(TypeError, match="unknown option 'colour'"):
        lucent.render(volume, colour=1)
    with pytest.raises(lucent.Error) as error:
        lucent.render(volume, preset="no-such-preset")
    assert error.value.exit_code == 1
    with pytest.raises(lucent.Error):
        lucent.render(volume, sample_distance=-1)
    with pytest.raises(TypeError, match="option 'iso' cannot take this str"):
        lucent.render(volume, iso="bone")
    with pytest.raises(TypeError, match="option 'crop' cannot take this tuple"):
        lucent.render(volume, crop=(0, 10**12, 0, 31, 0, 31))
    with pytest.raises(ValueError, match="background"):
        lucent.render(volume, background=(float("nan"), 0, 0))
    for call in (lambda: lucent.render(volume, threads=-1), lambda: lucent.slice(volume, threads=-1),
                 lambda: lucent.surface(volume, 300, threads=-1)):
        with pytest.raises(ValueError, match="threads"):
            call()
    with pytest.raises(lucent.Error):
        lucent.slice(volume, "axial", index=1000)
    with pytest.raises(ValueError, match="plane"):
        lucent.slice(volume, "oblique")
    with pytest.raises(lucent.Error):
        lucent.surface(volume, 1e9)
    with pytest.raises(ValueError, match="decimate"):
        lucent.surface(volume, 300, decimate=0)


def test_png_helpers(tmp_path):
    image = numpy.zeros((3, 5, 4), numpy.uint8)
    image[1, 2] = (255, 128, 0, 255)
    lucent.save_png(image, tmp_path / "x.png")
    numpy.testing.assert_array_equal(read_png(tmp_path / "x.png"), image)
    assert lucent.show(image)._repr_png_() == lucent.to_png(image)
    (tmp_path / "folder.png").mkdir()
    with pytest.raises(lucent.Error, match="not a regular file"):
        lucent.save_png(image, tmp_path / "folder.png")


def test_python_example_runs(cli, phantom, tmp_path):
    import os
    import subprocess
    import sys

    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python",
                           "render_png.py")
    out = tmp_path / "example.png"
    done = subprocess.run([sys.executable, example, str(phantom), str(out), "ct-bone"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    run_cli(cli, "render", phantom, "-o", tmp_path / "cli.png", "--preset", "ct-bone",
            "--view", "left")
    numpy.testing.assert_array_equal(read_png(out), read_png(tmp_path / "cli.png"))
    missing = subprocess.run([sys.executable, example, str(tmp_path / "none.nii"), str(out)],
                             capture_output=True, text=True)
    assert missing.returncode == 2 and "none.nii" in missing.stderr
