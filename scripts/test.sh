#!/usr/bin/env bash
# Set up (Debian packages), build, and run the whole test suite (ctest over doctest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j 2
