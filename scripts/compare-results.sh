#!/usr/bin/env bash
# Compares two `paper_repro` output folders (e.g. a cold and a warm run, or a branch against a
# baseline): every tables/*.tex and tables|figures/*.json present in the first folder must exist in
# the second with the same content, ignoring
#   - .tex header comments (lines starting with %: commit, config hash, timing provenance),
#   - runtime cells: .tex columns headed "sec./shape" and the runtime quotes of tab:negative-insights,
#   - run-record fields that are not results (only `values` is compared) and the runtime values
#     inside it (seconds_per_shape, *_seconds*, and what tab:negative-insights derives from them),
#   - the --cache-dir part of paths to the built-in benchmark in messages.
# Figures' PDF/PNG files are not compared (their record's `values` are).
#
#   scripts/compare-results.sh results-cold results-warm        # exit 0: equal, 1: differences
#   scripts/compare-results.sh --exact A B                       # .tex byte for byte (headers and runtimes too)
set -euo pipefail

exact=0
if [[ "${1:-}" == "--exact" ]]; then
  exact=1
  shift
fi
if [[ $# -ne 2 ]]; then
  echo "usage: $0 [--exact] FIRST_RESULTS_DIR SECOND_RESULTS_DIR" >&2
  exit 2
fi
for dir in "$1" "$2"; do
  if [[ ! -d "$dir" ]]; then
    echo "$0: $dir: not a directory" >&2
    exit 2
  fi
done

exec /usr/bin/python3 - "$1" "$2" "$exact" <<'PY'
import json
import pathlib
import re
import sys

first, second, exact = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3] == "1"
RUNTIME_KEY = re.compile(r"(^seconds_per_shape$|seconds|^fastest_approximation$)")
RUNTIME_TEXT = re.compile(r"\d+(\.\d+)?(e-?\d+)? s\b")  # "0.123 s per shape against 0.456 s"
FASTER = re.compile(r"\((not )?faster\)")               # tab:negative-insights' verdict on those runtimes
CACHE_PATH = re.compile(r"[^\s(]*/synthetic/[0-9a-f]+/")   # the built-in benchmark inside a --cache-dir


def unruntimed(text):
    return CACHE_PATH.sub("<cache>/synthetic/<options>/", FASTER.sub("(<runtime>)", RUNTIME_TEXT.sub("<runtime> s", text)))


def tex_body(path):
    """The table without header comments, runtime columns masked."""
    lines = [l for l in path.read_text().splitlines() if not l.startswith("%")]
    runtime_columns = set()
    out = []
    for line in lines:
        cells = line.split("&")
        if "sec./shape" in line:
            runtime_columns = {i for i, c in enumerate(cells) if "sec./shape" in c}
        elif runtime_columns and len(cells) > 1 and line.rstrip().endswith("\\\\"):
            last = len(cells) - 1
            for i in runtime_columns:
                if i < len(cells):
                    tail = " \\\\" if i == last else ""
                    cells[i] = " <runtime>" + tail
            line = "&".join(cells)
        out.append(unruntimed(line))
    return out


def masked(value, key=""):
    if isinstance(value, dict):
        return {k: ("<runtime>" if RUNTIME_KEY.search(k) else masked(v, k)) for k, v in value.items()}
    if isinstance(value, list):
        return [masked(v, key) for v in value]
    if isinstance(value, str):
        return unruntimed(value)
    return value


def negative_insights_values(values):
    # The approximations row's verdict depends on which method was fastest in this run's timings.
    row = values.get("rows", {}).get("approximations")
    if isinstance(row, dict):
        row["agrees_with_paper"] = "<runtime>"
        row["observation"] = re.sub(r"^\S+ takes", "<method> takes", row.get("observation", ""))
    return values


def first_difference(a, b, where=""):
    if type(a) != type(b):
        return f"{where}: {json.dumps(a)[:120]} vs {json.dumps(b)[:120]}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}/{k}: only in {'second' if k not in a else 'first'}"
            d = first_difference(a[k], b[k], f"{where}/{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {json.dumps(a)[:120]} vs {json.dumps(b)[:120]}"


differences, compared = [], 0
for path in sorted(first.glob("*/*.tex")) + sorted(first.glob("*/*.json")):
    relative = path.relative_to(first)
    other = second / relative
    if not other.exists():
        differences.append(f"{relative}: missing in {second}")
        continue
    compared += 1
    if path.suffix == ".tex":
        a = path.read_text().splitlines() if exact else tex_body(path)
        b = other.read_text().splitlines() if exact else tex_body(other)
        if a != b:
            line = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            shown = lambda lines: lines[line][:150] if line < len(lines) else "<end>"
            differences.append(f"{relative}: line {line + 1}: {shown(a)!r} vs {shown(b)!r}")
    else:
        va = json.loads(path.read_text()).get("values", {})
        vb = json.loads(other.read_text()).get("values", {})
        if path.stem == "tab_negative_insights":
            va, vb = negative_insights_values(va), negative_insights_values(vb)
        d = first_difference(masked(va), masked(vb))
        if d:
            differences.append(f"{relative}: values{d}")

for d in differences:
    print(d)
print(f"compare-results: {compared} files compared, {len(differences)} differ"
      + (" (exact .tex)" if exact else " (header comments and runtime cells ignored)"))
sys.exit(1 if differences else 0)
PY
