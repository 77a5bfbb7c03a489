#!/usr/bin/env bash
# Fuzzes every reader of outside input (tests/fuzz) with libFuzzer + ASan + UBSan, a bounded time
# each. Findings (crash-*, leak-*, timeout-*, oom-*) are copied to tests/fuzz/regressions/<target>/,
# where the normal build's ctest replays them; the script then exits 1.
# Usage: scripts/fuzz.sh [seconds per target (default 60)] [target ...]
# Targets: mesh_off mesh_ply mesh_obj tosca_ascii tosca_mat vts manifest config
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(mesh_off mesh_ply mesh_obj tosca_ascii tosca_mat vts manifest config)

if ! command -v clang++ > /dev/null; then
  echo "fuzz: installing clang (Debian package) for libFuzzer" >&2
  sudo_cmd=""; [[ $(id -u) -eq 0 ]] || sudo_cmd=sudo
  $sudo_cmd apt-get install -y --no-install-recommends clang
fi

build=build-fuzz
mkdir -p "$build"
cmake -S . -B "$build" -G Ninja -DPR_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

found=0
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  findings="$build/findings/$target"
  rm -rf "$findings"
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$target"/* "$corpus"/ 2> /dev/null || true
  # Kept findings first: each must now run clean under the sanitizers.
  if compgen -G "tests/fuzz/regressions/$target/*" > /dev/null; then
    if ! "$build/tests/fuzz/fuzz_$target" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
        tests/fuzz/regressions/"$target"/* > "$build/replay_$target.log" 2>&1; then
      echo "fuzz: $target: a kept regression input fails again (log: $build/replay_$target.log)" >&2
      found=1
    fi
  fi
  echo "fuzz: $target for ${seconds}s" >&2
  # Bounds: 10 s per input is a hang, 2 GiB RSS or a 1 GiB single allocation is unbounded memory.
  "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" \
    > "$build/fuzz_$target.log" 2>&1 || true
  grep -a -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/fuzz_$target.log" | tr '\n' ' ' >&2 || true
  echo >&2
  shopt -s nullglob
  artifacts=("$findings"/crash-* "$findings"/leak-* "$findings"/timeout-* "$findings"/oom-* "$findings"/slow-unit-*)
  shopt -u nullglob
  if [[ ${#artifacts[@]} -gt 0 ]]; then
    mkdir -p tests/fuzz/regressions/"$target"
    cp "${artifacts[@]}" tests/fuzz/regressions/"$target"/
    echo "fuzz: $target: ${#artifacts[@]} finding(s), copied to tests/fuzz/regressions/$target/ (log: $build/fuzz_$target.log)" >&2
    found=1
  fi
done
exit "$found"
