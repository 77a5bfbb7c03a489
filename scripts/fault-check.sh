#!/usr/bin/env bash
# Fault checks on whole `paper_repro all` runs of the small built-in benchmark (about 2-3 x the time
# of one such run, so not part of ctest; tests/faults_test.cpp checks the same on a few tables):
#  1. kill and resume: an uninterrupted `all` (in its own cache, alongside the rest of this step) and
#     an `all` killed with SIGKILL twice -- a random 0-20 s after its first table is written, then
#     mid-extraction after a random 1-40 new cache entries of the restarted run -- and resumed.
#     Every table and figure data file must equal the uninterrupted run's byte for byte, except the
#     cells that time something (scripts/fault-compare.py names them), and `cache verify` must report
#     no corrupt entry.
#  2. read-only inputs: `all --datasets faust_reg,tosca` on prepared copies of the benchmark, with the
#     data root and experiments/ read-only (read-only bind mounts as root, file modes otherwise): every
#     table must run and the data must be unchanged.
# Usage: scripts/fault-check.sh [work dir (default /tmp/paper_repro-fault-check)]
# Environment: PAPER_REPRO_BIN (default build/paper_repro/paper_repro; copied first, so a rebuild
# during the check does not change it), FAULT_CHECK_SEED (random seed, printed).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
bin=${PAPER_REPRO_BIN:-$repo/build/paper_repro/paper_repro}
work=${1:-/tmp/paper_repro-fault-check}
seed=${FAULT_CHECK_SEED:-$RANDOM}
RANDOM=$seed
[[ -x $bin ]] || { echo "fault-check: $bin not found (build first, or set PAPER_REPRO_BIN)" >&2; exit 2; }

mounts=()
cleanup() {
  for m in "${mounts[@]}"; do umount -l "$m" 2> /dev/null || true; done
  [[ -n ${child:-} ]] && kill -9 "$child" 2> /dev/null || true
  [[ -n ${reference:-} ]] && kill -9 "$reference" 2> /dev/null || true
}
trap cleanup EXIT
for m in "$work"/data "$work"/experiments; do umount -l "$m" 2> /dev/null || true; done
[[ -d $work ]] && chmod -R u+w "$work" && rm -rf "$work"
mkdir -p "$work/bin"
cp "$bin" "$work/bin/paper_repro"
bin=$work/bin/paper_repro
# The configs are read from a copy, so edits to experiments/ during the check change neither run.
cp -r "$repo/experiments" "$work/experiments-frozen"
export PAPER_REPRO_EXPERIMENTS=$work/experiments-frozen
common=(--synthetic-size small --quiet --data-root "$work/empty-data")
failed=0
fail() { echo "fault-check: FAIL: $*" >&2; failed=1; }
entries() { find "$1/entries" -name '*.bin' 2> /dev/null | wc -l; }
now() { date +%s; }
elapsed() { echo $(($(now) - $1)); }

echo "fault-check: seed $seed, work dir $work" >&2

# --- 1. kill and resume ---
# The uninterrupted run shares no file with the killed one, so it runs alongside (cores permitting).
t_reference=$(now)
"$bin" "${common[@]}" --cache-dir "$work/reference-cache" --out "$work/reference" all > "$work/reference.log" 2>&1 &
reference=$!
t=$(now)
run_all() { "$bin" "${common[@]}" --cache-dir "$work/cache" --out "$work/out" all >> "$work/killed.log" 2>&1 & child=$!; }
# Kill 1: a random 0-20 s after the first table is written.
run_all
delay=$((RANDOM % 21))
until compgen -G "$work/out/tables/*.tex" > /dev/null; do
  kill -0 "$child" 2> /dev/null || { fail "the run ended before its first table"; break; }
  sleep 0.2
done
first=$(ls "$work/out/tables/"*.tex 2> /dev/null | head -1)
sleep "$delay"
kill -9 "$child" 2> /dev/null && wait "$child" 2> /dev/null || true
echo "fault-check: kill 1: ${delay} s after $(basename "${first:-none}"), $(ls "$work/out/tables/"*.tex | wc -l) tables, $(entries "$work/cache") entries" >&2
# Kill 2: mid-extraction of the restarted run, after a random 1-40 new entries.
run_all
more=$((1 + RANDOM % 40))
target=$(($(entries "$work/cache") + more))
until (($(entries "$work/cache") >= target)); do
  kill -0 "$child" 2> /dev/null || { fail "the restarted run ended before $more new entries"; break; }
  sleep 0.05
done
kill -9 "$child" 2> /dev/null && wait "$child" 2> /dev/null || true
child=
echo "fault-check: kill 2: after $more new entries, $(entries "$work/cache") entries" >&2
"$bin" --cache-dir "$work/cache" cache verify > "$work/verify-killed.log" 2>&1 || fail "cache verify after the kills: $(tail -1 "$work/verify-killed.log")"
echo "fault-check: after the kills: $(tail -1 "$work/verify-killed.log")" >&2
"$bin" "${common[@]}" --cache-dir "$work/cache" --out "$work/out" all > "$work/resumed.log" 2>&1 ||
  fail "the resumed run failed (log: $work/resumed.log)"
echo "fault-check: killed twice + resumed: $(elapsed "$t") s; $(tail -1 "$work/resumed.log")" >&2
wait "$reference" || fail "the uninterrupted run failed (log: $work/reference.log)"
reference=
echo "fault-check: uninterrupted all: $(elapsed "$t_reference") s (ended $(stat -c %y "$work/reference.log" | cut -c12-19)), $(entries "$work/reference-cache") cache entries" >&2
"$bin" --cache-dir "$work/cache" cache verify > "$work/verify.log" 2>&1 || fail "cache verify: $(tail -1 "$work/verify.log")"
grep -q " 0 corrupt" "$work/verify.log" || fail "cache verify: $(tail -1 "$work/verify.log")"
echo "fault-check: after the resumed run: $(tail -1 "$work/verify.log")" >&2
/usr/bin/python3 scripts/fault-compare.py "$work/reference" "$work/out" || fail "the resumed outputs differ from the uninterrupted run's"

# --- 2. read-only inputs ---
t=$(now)
view_dir=$(dirname "$(ls -d "$work"/reference-cache/synthetic/*/synth_faust_reg | head -1)")
mkdir -p "$work/data-rw"
for pair in synth_faust_reg:faust_reg synth_tosca:tosca; do
  cp -r "$view_dir/${pair%%:*}" "$work/data-rw/${pair##*:}"
  sed -i "s/^name: ${pair%%:*}\$/name: ${pair##*:}/" "$work/data-rw/${pair##*:}/manifest.yaml"
done
cp -r "$work/experiments-frozen" "$work/experiments-rw"
(cd "$work/data-rw" && find . -type f -print0 | sort -z | xargs -0 sha256sum > "$work/data.sha256")
(cd "$work/experiments-rw" && find . -type f -print0 | sort -z | xargs -0 sha256sum > "$work/experiments.sha256")
for name in data experiments; do
  mkdir -p "$work/$name"
  if [[ $(id -u) -eq 0 ]] && mount --bind "$work/$name-rw" "$work/$name" && mounts+=("$work/$name") &&
     mount -o remount,bind,ro "$work/$name"; then
    :
  else
    rmdir "$work/$name" 2> /dev/null || true
    cp -r "$work/$name-rw" "$work/$name" && chmod -R a-w "$work/$name"
  fi
  if touch "$work/$name/.probe" 2> /dev/null; then fail "$work/$name is not read-only"; rm -f "$work/$name/.probe"; fi
done
PAPER_REPRO_EXPERIMENTS="$work/experiments" "$bin" --synthetic-size small --quiet --data-root "$work/data" \
  --cache-dir "$work/cache" --out "$work/read-only-out" all --datasets faust_reg,tosca > "$work/read-only.log" 2>&1 ||
  fail "all on read-only inputs: $(tail -1 "$work/read-only.log") (log: $work/read-only.log)"
echo "fault-check: all --datasets faust_reg,tosca on read-only inputs: $(elapsed "$t") s; $(tail -1 "$work/read-only.log")" >&2
grep -q "Read-only file system\|Permission denied" "$work/read-only.log" && fail "a write into the read-only inputs was attempted"
(cd "$work/data" && sha256sum --quiet -c "$work/data.sha256") || fail "the read-only data changed"
(cd "$work/experiments" && sha256sum --quiet -c "$work/experiments.sha256") || fail "the read-only experiments/ changed"
[[ $(find "$work/data" "$work/experiments" -newer "$work/data.sha256" | wc -l) -eq 0 ]] || fail "files appeared in the read-only inputs"

if ((failed)); then echo "fault-check: FAILED (seed $seed; logs in $work)" >&2; exit 1; fi
echo "fault-check: all checks passed (seed $seed)" >&2
