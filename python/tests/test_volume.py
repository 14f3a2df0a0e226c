"""lucent.open / Volume / write: geometry and values against nibabel (another NIfTI reader),
the array is a zero-copy view, NumPy-made volumes, and errors."""

import numpy
import pytest

import lucent

RAS_FROM_LPS = numpy.diag([-1.0, -1.0, 1.0, 1.0])


def test_nifti_matches_nibabel(data_dir):
    nibabel = pytest.importorskip("nibabel", reason="python3-nibabel is not installed")
    path = data_dir / "mri_t1_head_chris_nifti" / "chris_t1.nii.gz"
    if not path.exists():
        pytest.skip("%s is absent" % path)
    volume = lucent.open(path)
    image = nibabel.load(str(path))
    expected = numpy.asanyarray(image.dataobj)  # (x, y, z) as stored
    assert volume.dims == tuple(expected.shape)
    # Lucent's array is (z, y, x); nibabel's (x, y, z): the same voxels transposed.
    numpy.testing.assert_array_equal(volume.array, expected.T)
    # NIfTI's affine is RAS; Lucent's world_from_index is LPS.
    numpy.testing.assert_allclose(volume.world_from_index, RAS_FROM_LPS @ image.affine, atol=1e-4)
    assert volume.modality == "MR"


def test_array_is_a_view_that_renders_see(phantom):
    volume = lucent.open(phantom)
    view = volume.array
    assert view.shape == (60, 72, 64) and view.dtype == numpy.int16
    assert numpy.shares_memory(view, volume.array)  # a second view: the same buffer
    before = lucent.render(volume, preset="ct-bone", size=(96, 96), transparent=True)
    view[:] = -1000  # air everywhere, through NumPy
    assert volume.range == (-1000.0, -1000.0)
    after = lucent.render(volume, preset="ct-bone", size=(96, 96), transparent=True)
    assert before[..., 3].any() and not after[..., 3].any()


def test_numpy_volume_renders_as_the_file(phantom):
    read = lucent.open(phantom)
    made = lucent.Volume(read.array.copy(), spacing=read.spacing, origin=read.origin,
                         direction=read.direction, modality="CT")
    assert made.dims == read.dims and made.spacing == read.spacing
    numpy.testing.assert_array_equal(made.world_from_index, read.world_from_index)
    numpy.testing.assert_array_equal(lucent.render(made, preset="ct-skin-bone", size=(128, 96)),
                                     lucent.render(read, preset="ct-skin-bone", size=(128, 96)))


def test_write_round_trip(tmp_path):
    rng = numpy.random.default_rng(7)
    values = rng.normal(size=(5, 6, 7)).astype(numpy.float32)
    direction = [[0, 1, 0], [1, 0, 0], [0, 0, -1]]
    volume = lucent.Volume(values, spacing=(0.5, 0.75, 2), origin=(10, -20, 30),
                           direction=direction)
    for name in ("v.nii.gz", "v.nrrd", "v.mha"):
        lucent.write(volume, tmp_path / name)
        back = lucent.open(tmp_path / name)
        numpy.testing.assert_array_equal(back.array, values)
        numpy.testing.assert_allclose(back.world_from_index, volume.world_from_index, atol=1e-5)


def test_world_from_index_is_origin_direction_spacing():
    volume = lucent.Volume(numpy.zeros((2, 3, 4), numpy.uint8), spacing=(2, 3, 4),
                           origin=(1, 2, 3), direction=[[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    m = volume.world_from_index
    numpy.testing.assert_allclose(m[:3, :3], volume.direction @ numpy.diag([2, 3, 4]))
    numpy.testing.assert_allclose(m @ [1, 1, 1, 1], [1 - 3, 2 + 2, 3 + 4, 1])


def test_errors_carry_message_and_code(tmp_path):
    with pytest.raises(lucent.Error) as error:
        lucent.open(tmp_path / "missing.nii")
    assert error.value.code == "not found" and error.value.exit_code == 2
    assert "missing.nii" in str(error.value)
    truncated = tmp_path / "t.nii"
    truncated.write_bytes(b"\x5c\x01\x00\x00" + b"\x00" * 100)
    with pytest.raises(lucent.Error) as error:
        lucent.open(truncated)
    assert error.value.exit_code == 2
    with pytest.raises(TypeError, match="unknown option 'spacng'"):
        lucent.open(tmp_path / "x.nii", spacng=(1, 1, 1))
    with pytest.raises(ValueError, match="max_memory"):
        lucent.open(tmp_path / "x.nii", max_memory=0)


def test_bad_arrays_are_refused():
    with pytest.raises(TypeError, match="int32"):
        lucent.Volume(numpy.zeros((2, 2, 2), numpy.int32))
    with pytest.raises(ValueError, match="3 dimensions"):
        lucent.Volume(numpy.zeros((2, 2), numpy.uint8))
    with pytest.raises(lucent.Error):
        lucent.Volume(numpy.zeros((2, 2, 2), numpy.uint8), spacing=(1, 0, 1))
    with pytest.raises(lucent.Error):
        lucent.Volume(numpy.zeros((0, 2, 2), numpy.uint8))


def test_big_endian_arrays_keep_their_values():
    values = numpy.arange(-4, 4, dtype=">i2").reshape(2, 2, 2)
    numpy.testing.assert_array_equal(lucent.Volume(values).array, values)


def test_non_contiguous_arrays_are_copied_in_order():
    values = numpy.arange(4 * 5 * 6, dtype=numpy.uint16).reshape(6, 5, 4)
    flipped = values[::-1, :, ::2]
    numpy.testing.assert_array_equal(lucent.Volume(flipped).array, flipped)
