#!/usr/bin/env bash
# The Debian packages that own every shared library the given binaries load (ldd, each path
# resolved through dpkg -S), one a line, sorted. The Dockerfile's runtime stage installs this list,
# plus the programs and plug-ins paper_repro starts or loads at run time, which ldd cannot see.
# Usage: scripts/runtime-packages.sh BINARY...
set -euo pipefail
[[ $# -gt 0 ]] || { echo "usage: runtime-packages.sh BINARY..." >&2; exit 2; }

candidates() {  # a library path as given, with /lib <-> /usr/lib (merged /usr), and resolved
  local path=$1 real
  real=$(readlink -f "$path")
  printf '%s\n' "$path" "${path/#\/usr\/lib\//\/lib\/}" "${path/#\/lib\//\/usr\/lib\/}" \
    "$real" "${real/#\/usr\/lib\//\/lib\/}" "${real/#\/lib\//\/usr\/lib\/}"
}

libraries=()
for binary in "$@"; do
  [[ -x $binary ]] || { echo "runtime-packages: $binary: not an executable file" >&2; exit 1; }
  ldd_output=$(ldd "$binary") || { echo "runtime-packages: $binary: ldd failed" >&2; exit 1; }
  if grep -q 'not found' <<< "$ldd_output"; then
    echo "runtime-packages: $binary: libraries not found: $(grep 'not found' <<< "$ldd_output" | awk '{ print $1 }' | tr '\n' ' ')" >&2
    exit 1
  fi
  # "libfoo.so.1 => /path/libfoo.so.1 (0x...)" and the loader's own "/lib64/ld-linux-x86-64.so.2 (0x...)".
  mapfile -t -O ${#libraries[@]} libraries < <(awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }' <<< "$ldd_output")
done

# One dpkg -S for every candidate path (it reads the whole file database on each call): "pkg[, pkg]: path".
declare -A owner_of
mapfile -t all_candidates < <(for library in "${libraries[@]}"; do candidates "$library"; done | sort -u)
while IFS= read -r line; do
  path=${line##*: }
  owners=${line%: *}
  owner_of[$path]=${owners%%,*}
done < <(dpkg -S "${all_candidates[@]}" 2> /dev/null | grep -v '^diversion ' || true)

packages=()
for library in "${libraries[@]}"; do
  package=""
  while read -r candidate; do
    if [[ -n ${owner_of[$candidate]:-} ]]; then package=${owner_of[$candidate]}; break; fi
  done < <(candidates "$library")
  [[ -n $package ]] || { echo "runtime-packages: no Debian package owns $library" >&2; exit 1; }
  packages+=("${package%%:*}")
done
printf '%s\n' "${packages[@]}" | sort -u
