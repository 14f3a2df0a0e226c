"""Fixtures for the lucent module's tests: the CLI built beside it (the oracle for renders,
slices and meshes), a phantom it writes, and the shared datasets."""

import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("LUCENT_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("LUCENT_CLI (the lucent program) is not set; run through ctest")
    return path


@pytest.fixture(scope="session")
def data_dir():
    folder = pathlib.Path(os.environ.get("LUCENT_DATA_DIR") or
                          os.environ.get("LUCENT_DEFAULT_DATA_DIR", "../shared/data"))
    if not folder.is_dir():
        pytest.skip("shared datasets not found at %s (set LUCENT_DATA_DIR)" % folder)
    return folder


@pytest.fixture(scope="session")
def phantom(cli, tmp_path_factory):
    """The CLI's CT head phantom, 64x72x60 int16 HU at 1.5 x 1.5 x 2 mm."""
    path = tmp_path_factory.mktemp("phantom") / "p.nii"
    subprocess.run([cli, "phantom", "--dims", "64,72,60", "--spacing", "1.5,1.5,2", str(path)],
                   check=True, capture_output=True)
    return path


def run_cli(cli, *args):
    return subprocess.run([cli, *map(str, args)], check=True, capture_output=True, text=True)
