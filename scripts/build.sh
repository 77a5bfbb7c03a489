#!/usr/bin/env bash
# Configure and build paper_repro in ./build (Release, -O2, no -march=native).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release ${PR_CMAKE_ARGS:-}
cmake --build build -j "$(nproc)"
