#!/usr/bin/env bash
# Installs the Debian 12 packages Lucent needs and builds it (Release, into build/release).
# Used by both README commands; safe to run again. Arguments name build targets (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libgdcm-dev libpng-dev zlib1g-dev libjpeg-dev libtiff-dev libgif-dev
  libcli11-dev nlohmann-json3-dev libmeshoptimizer-dev libpugixml-dev libblosc-dev libzstd-dev
  libdeflate-dev  # whole-buffer inflate of .nii.gz / NRRD / MetaImage streams
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-zarr python3-numcodecs  # the OME-Zarr tests' independent reader and writer
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
  python3-nibabel python3-pil  # independent NIfTI and PNG readers for the Python tests
  python3-distributed  # lucent.batch (Dask) and its LocalCluster test
  qt6-base-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "lucent setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi

cmake --preset release >/dev/null
cmake --build --preset release ${1:+--target "$@"}
