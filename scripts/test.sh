#!/usr/bin/env bash
# README command 2: set up, build from scratch, and run the whole test suite.
# Real datasets are read from ../shared/data when present (tests skip with a message otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/check-format.sh
rm -rf build/release
bash scripts/setup.sh
ctest --preset release -j2 --timeout 600
