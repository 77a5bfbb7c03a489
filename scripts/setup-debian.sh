#!/usr/bin/env bash
# One set-up script for a fresh Debian 12 machine, used by the README, the Dockerfile and .ci/run.
# Installs only Debian packages; nothing is downloaded from anywhere else.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build git pkg-config ca-certificates
  libeigen3-dev libspectra-dev libsuitesparse-dev libmumps-seq-dev libopenblas0-pthread
  libopenmesh-dev libcgal-dev libcgal-demo libpcl-dev libopen3d-dev open3d-gui-data
  libyaml-cpp-dev libceres-dev doctest-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libtbb-dev libmatio-dev libbenchmark-dev libssl-dev clang-format
  gnuplot-nox xvfb xauth libcairo2-dev
  latexmk texlive-latex-recommended texlive-latex-extra
  pybind11-dev python3-dev python3-numpy python3-scipy python3-pytest
)
# clang-format: the suite's format:check test (scripts/format.sh --check).
# latexmk and TeX: `paper_repro paper` compiles the paper with the generated tables (placeins is
# in texlive-latex-extra). pybind11 and Debian's Python with NumPy/SciPy/pytest: the Python module
# (build/python/) and its tests. clang (for scripts/fuzz.sh) is installed by that script when used.

# `setup-debian.sh FILE [PACKAGE...]` installs the packages listed in FILE (one a line) and the
# PACKAGEs instead: the Dockerfile's runtime stage, with the list scripts/runtime-packages.sh
# derived from the built binary.
if [ $# -gt 0 ]; then
  [ -f "$1" ] || { echo "setup-debian: $1: no such package list" >&2; exit 1; }
  mapfile -t PACKAGES < <(grep -v '^[[:space:]]*\(#\|$\)' "$1")
  PACKAGES+=("${@:2}")
  [ ${#PACKAGES[@]} -gt 0 ] || { echo "setup-debian: $1: no package listed" >&2; exit 1; }
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "setup-debian: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
