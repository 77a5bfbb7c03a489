#!/usr/bin/env bash
# How DGM and the 48-eigenpair spectrum scale with the mesh size: `paper_repro bench` on the bench
# mesh and on 1 and 2 rounds of its Loop subdivision (about 7k, 28k and 110k vertices for the
# default 6,910-vertex humanoid; nothing is written to disk), then, per stage, the exponent p of
# seconds ∝ n^p between the smallest and every larger mesh, from the machine-readable stage lines,
# and per mesh the default DGM `paper` path's ratios (to its bound, and its bound to the SPD one).
# Usage: scripts/bench-scale.sh [--mesh FILE] [--repeats N] [--levels "0 1 2"] [-- global options, e.g. --threads 1]
set -euo pipefail
cd "$(dirname "$0")/.."
cli=./build/paper_repro/paper_repro
mesh=()
repeats=3
levels="0 1 2"
global=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --mesh) mesh=(--mesh "$2"); shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --levels) levels="$2"; shift 2 ;;
    --) shift; global=("$@"); break ;;
    *) echo "bench-scale.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for level in $levels; do
  "$cli" "${global[@]}" bench "${mesh[@]}" --subdivide "$level" --stages operators,dgm,spectral \
    --repeats "$repeats" |
    awk '{ print > "/dev/stderr" }  # the full report, as it comes
         /^bench: / { for (i = 1; i <= NF; ++i) if ($i ~ /^\(/) { n = substr($i, 2); break } }
         /^stage=/ { print n, $0 }' >> "$out"
done
echo "scale exponents p (seconds ~ n^p) against the smallest mesh, from wall and from process CPU medians"
echo "(on a shared machine the wall time includes other processes' time; the CPU time does not):"
awk '{ n = $1; name = ""; t = ""; c = ""
       for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "stage") name = kv[2]; if (kv[1] == "median_s") t = kv[2]; if (kv[1] == "cpu_median_s") c = kv[2] }
       if (!(name in n0)) { n0[name] = n; t0[name] = t; c0[name] = c; order[++count] = name; next }
       line[name] = line[name] sprintf("  %d->%d vertices: p_wall = %.2f (%.4g s -> %.4g s), p_cpu = %.2f (%.4g s -> %.4g s)", n0[name], n,
                                       log(t / t0[name]) / log(n / n0[name]), t0[name], t, log(c / c0[name]) / log(n / n0[name]), c0[name], c) }
     END { for (i = 1; i <= count; ++i) if (order[i] in line) printf "  %-16s%s\n", order[i], line[order[i]] }' "$out"
echo "DGM paper, default path (the heat.mumps_min_vertices size rule), per mesh, same-run ratios wall (CPU):"
awk '{ n = $1; name = ""; r = ""; c = ""
       for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "stage") name = kv[2]; if (kv[1] == "ratio") r = kv[2]; if (kv[1] == "cpu_ratio") c = kv[2] }
       if (name == "paper_default_bound") bound[n] = sprintf("its bound / SPD bound = %.2f (%.2f)", r, c)
       if (name == "dgm_paper_default") { dgm[n] = sprintf("DGM / its bound = %.2f (%.2f)", r, c); sizes[++count] = n } }
     END { for (i = 1; i <= count; ++i) printf "  %d vertices: %s, %s\n", sizes[i], dgm[sizes[i]], bound[sizes[i]] }' "$out"
