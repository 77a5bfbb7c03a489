#!/usr/bin/env bash
# release: the source archive carries the configs, manifests and checksums, no meshes, is
# byte-reproducible, and its version is CITATION.cff's, the one the program reports.
# Usage: tests/release_test.sh <source dir> <paper_repro binary> <scratch dir>
set -euo pipefail
src=$1
cli=$2
scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
# The archive is made from git; a source tree without its history (a Docker build context without
# .git) cannot make one, and the test says so as a skip (ctest SKIP_RETURN_CODE 77).
if ! git -C "$src" rev-parse --verify -q HEAD > /dev/null; then
  echo "SKIP: $src is not a git checkout" >&2
  exit 77
fi
fail() { echo "FAIL: $*" >&2; exit 1; }

version=$(sed -n 's/^version:[ ]*"\{0,1\}\([0-9.]*\)"\{0,1\}[ ]*$/\1/p' "$src/CITATION.cff")
[[ -n "$version" ]] || fail "CITATION.cff has no version"
"$cli" --version | grep -qx "$version" || fail "paper_repro --version is '$("$cli" --version)', CITATION.cff says $version"
"$cli" --quiet env | grep -q "\"version\": \"$version\"" || fail "env report does not name version $version"

# The archive of this repository.
"$src/scripts/source-archive.sh" "$src" "$version" "$scratch/a" > /dev/null
"$src/scripts/source-archive.sh" "$src" "$version" "$scratch/b" > /dev/null
archive="$scratch/a/paper_repro-${version}.tar.gz"
cmp -s "$archive" "$scratch/b/paper_repro-${version}.tar.gz" || fail "two archives of one commit differ"
(cd "$scratch/a" && sha256sum -c --quiet "paper_repro-${version}.tar.gz.sha256") || fail "archive .sha256 does not match"
mkdir "$scratch/x" && tar -xzf "$archive" -C "$scratch/x"
root="$scratch/x/paper_repro-${version}"
for need in CITATION.cff CMakeLists.txt README.md Dockerfile manifests/README.md experiments/tab_fair_vlad.yaml \
            experiments/descriptors.yaml scripts/setup-debian.sh SHA256SUMS; do
  [[ -f "$root/$need" ]] || fail "archive lacks $need"
done
(cd "$root" && sha256sum -c --quiet SHA256SUMS) || fail "SHA256SUMS does not match the archive's files"
grep -q " experiments/tab_fair_vlad.yaml$" "$root/SHA256SUMS" || fail "SHA256SUMS does not list the configs"
if find "$root" -type f \( -iname '*.off' -o -iname '*.ply' -o -iname '*.obj' -o -iname '*.mat' \) | grep -q .; then
  fail "archive contains mesh files"
fi

# A repository with a committed mesh is refused, naming the file.
repo="$scratch/with-mesh"
mkdir -p "$repo/data" && git -C "$repo" init -q
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$repo/data/tr_reg_000.off"
echo x > "$repo/README.md"
git -C "$repo" add . && git -C "$repo" -c user.name=t -c user.email=t@t commit -qm fixture
if "$src/scripts/source-archive.sh" "$repo" "$version" "$scratch/c" 2> "$scratch/refused.err"; then
  fail "an archive with a committed mesh was written"
fi
grep -q "tr_reg_000.off" "$scratch/refused.err" || fail "refusal does not name the mesh: $(cat "$scratch/refused.err")"
[[ ! -e "$scratch/c/paper_repro-${version}.tar.gz" ]] || fail "refused archive left a file behind"
echo "release archive ok: $(wc -l < "$root/SHA256SUMS") files"
