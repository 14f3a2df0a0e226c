"""python3 -m lucent.batch on a Dask LocalCluster of 2 workers over shared studies, one of them
unreadable on purpose: every other study's output equals the CLI's render, the failure is in the
report with its message, and a second run skips what is done."""

import json
import os
import subprocess
import sys

import numpy
import pytest

from conftest import run_cli
from test_render_slice_surface import read_png


def run_batch(*args):
    return subprocess.run([sys.executable, "-m", "lucent.batch", *map(str, args)],
                          capture_output=True, text=True, timeout=600)


def test_render_batch_on_a_local_cluster(cli, data_dir, tmp_path):
    pytest.importorskip("distributed", reason="python3-distributed is not installed")
    studies = [data_dir / "classic_carp_ct_nifti" / "carp.nii.gz",
               data_dir / "mri_t1_head_chris_nifti" / "chris_t1.nii.gz",
               data_dir / "ct_head_phantom_philips_1mm_dicom"]
    if not all(s.exists() for s in studies):
        pytest.skip("shared studies absent")
    broken = tmp_path / "broken.nii"
    broken.write_bytes(b"\x5c\x01\x00\x00" + b"\x00" * 400)  # a NIfTI header claiming nothing
    listing = tmp_path / "studies.txt"
    listing.write_text("\n".join(map(str, studies + [broken])) + "\n")
    out = tmp_path / "out"

    first = run_batch("render", "--list", listing, "-o", out, "--size", "96x80", "--workers", "2")
    assert first.returncode == 2, first.stderr
    report = json.loads((out / "batch-report.json").read_text())
    assert (report["done"], report["failed"], report["skipped"]) == (3, 1, 0)
    failure = next(r for r in report["results"] if r["status"] == "failed")
    assert failure["study"] == str(broken) and "broken.nii" in failure["error"]
    for study, name in zip(studies, ("carp", "chris_t1", "ct_head_phantom_philips_1mm_dicom")):
        expected = tmp_path / (name + "-cli.png")
        run_cli(cli, "render", study, "-o", expected, "--size", "96x80")
        numpy.testing.assert_array_equal(read_png(out / (name + ".png")), read_png(expected))

    again = run_batch("render", "--list", listing, "-o", out, "--size", "96x80", "--workers", "2")
    report = json.loads((out / "batch-report.json").read_text())
    assert again.returncode == 2
    assert (report["done"], report["failed"], report["skipped"]) == (0, 1, 3)
    assert not [f for f in os.listdir(out) if f.startswith(".lucent-")]  # no temporaries left


def test_bad_arguments_are_one_line(tmp_path):
    for args, message in ((["render", "-o", tmp_path], "no studies"),
                          (["render", "x", "-o", tmp_path, "--size", "0x5"], "--size"),
                          (["render", "x", "-o", tmp_path, "--frames", "0"], "--frames"),
                          (["render", "--each", tmp_path / "none", "-o", tmp_path], "not a folder"),
                          (["sculpt", "x", "-o", tmp_path], "invalid choice"),
                          (["render", "x", "-o", __file__], "-o")):
        done = run_batch(*args)
        assert done.returncode != 0 and message in done.stderr, (args, done.stderr)
