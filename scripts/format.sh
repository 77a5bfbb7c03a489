#!/usr/bin/env bash
# Formats every tracked C++ file with the repository's .clang-format (Debian's clang-format 14).
#   scripts/format.sh           # rewrite the files in place
#   scripts/format.sh --check   # change nothing; list the files that differ and exit 1 if any do
set -euo pipefail
cd "$(dirname "$0")/.."
check=0
if [[ "${1:-}" == "--check" ]]; then check=1; shift; fi
[[ $# -eq 0 ]] || { echo "usage: $0 [--check]" >&2; exit 2; }
command -v clang-format > /dev/null || { echo "$0: clang-format not found (scripts/setup-debian.sh installs it)" >&2; exit 2; }
# Tracked files when this is a git checkout; every C++ file of the source folders otherwise (an archive).
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp' '*.cc')
else
  mapfile -t files < <(find src experiments paper_repro tests python figures -type f \( -name '*.cpp' -o -name '*.h' \) 2> /dev/null | sort)
fi
if [[ $check -eq 0 ]]; then
  clang-format -i "${files[@]}"
  echo "format: ${#files[@]} files formatted"
  exit 0
fi
differing=0
for file in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$file" > /dev/null 2>&1; then
    echo "format: $file differs from .clang-format (run scripts/format.sh)"
    differing=$((differing + 1))
  fi
done
if [[ $differing -gt 0 ]]; then
  echo "format: $differing of ${#files[@]} files need formatting" >&2
  exit 1
fi
echo "format: all ${#files[@]} files formatted"
