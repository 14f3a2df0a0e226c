#!/usr/bin/env bash
# README command 1: set up, build, and render the built-in CT head phantom to a PNG.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh lucent
mkdir -p out
./build/release/bin/lucent phantom out/head-phantom.nii.gz
./build/release/bin/lucent render out/head-phantom.nii.gz -o out/head-phantom.png --preset ct-skin-bone --view anterior
echo "lucent demo: rendered $(pwd)/out/head-phantom.png"
