#!/usr/bin/env bash
# The release's source archive: git archive of HEAD (committed files only: manifests, configs,
# sources, CITATION.cff) with a SHA256SUMS of every file inside it, written as
# <out>/paper_repro-<version>.tar.gz plus <out>/paper_repro-<version>.tar.gz.sha256.
# Refuses (exit 1, naming the files) if any mesh or dataset file would be distributed.
# Usage: scripts/source-archive.sh <source dir> <version> <output dir>
set -euo pipefail
source_dir=$1
version=$2
out_dir=$3
name="paper_repro-${version}"
mkdir -p "$out_dir"
staging=$(mktemp -d "${out_dir}/.${name}.staging.XXXXXX")
trap 'rm -rf "$staging"' EXIT

git -C "$source_dir" archive --format=tar --prefix="${name}/" HEAD | tar -x -C "$staging"

# Third-party meshes and dataset files are never part of a release.
meshes=$(cd "$staging" && find . -type f \( -iname '*.off' -o -iname '*.ply' -o -iname '*.obj' \
  -o -iname '*.mat' -o -iname '*.vert' -o -iname '*.tri' -o -iname '*.vts' -o -iname '*.npy' \) | sort)
if [[ -n "$meshes" ]]; then
  echo "source-archive: refusing to package mesh/dataset files:" >&2
  echo "$meshes" >&2
  exit 1
fi
if [[ -n "$(git -C "$source_dir" status --porcelain --untracked-files=no)" ]]; then
  echo "source-archive: note: the working tree has uncommitted changes; the archive is HEAD only" >&2
fi

# Checksums of the release's contents, in the archive itself (verify with: sha256sum -c SHA256SUMS).
(cd "$staging/$name" && find . -type f ! -name SHA256SUMS -printf '%P\n' | LC_ALL=C sort |
  xargs -d '\n' sha256sum > SHA256SUMS)

# Reproducible bytes: fixed order, owner and mtime (the commit's time), no gzip timestamp.
commit_time=$(git -C "$source_dir" log -1 --format=%ct HEAD)
archive="${out_dir}/${name}.tar.gz"
tar -C "$staging" --sort=name --owner=0 --group=0 --numeric-owner --mtime="@${commit_time}" \
  -cf - "$name" | gzip -9 -n > "${archive}.partial"
mv "${archive}.partial" "$archive"
(cd "$out_dir" && sha256sum "${name}.tar.gz" > "${name}.tar.gz.sha256.partial" &&
  mv "${name}.tar.gz.sha256.partial" "${name}.tar.gz.sha256")
echo "source-archive: ${archive} ($(wc -c < "$archive") bytes, $(wc -l < "$staging/$name/SHA256SUMS") files)"
