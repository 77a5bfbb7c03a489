#!/usr/bin/env bash
# Builds the image with rootful podman and runs the README's `docker run` lines with it, as a new
# user would on a Debian 12 machine without an image registry. Not part of .ci/run (it compiles
# the project and runs its test suite inside the image: most of an hour on 2 cores).
#
#   scripts/container-check.sh [--keep] [--no-build] [--prepare-only]
#
#   --keep          keep the scratch folder (results, cache, prepared data) and print where it is
#   --no-build      use the existing paper_repro image instead of building it
#   --prepare-only  stop after steps 1 and 2 (tools, containers.conf, base image)
#
# 1. Installs podman, runc and debootstrap from Debian when missing, and writes
#    /etc/containers/containers.conf with `default_ulimits = []` when there is none (podman's
#    default file-limit request is refused on machines that cap it).
# 2. Makes the Dockerfile's base image, docker.io/library/debian:bookworm, unless it exists: a
#    `debootstrap --variant=minbase bookworm` root file system from the Debian mirror this machine's
#    apt already uses (read from /etc/apt/sources.list.d/), with this machine's Debian apt sources,
#    imported with `podman import`. No image registry is contacted.
# 3. Builds both stages (`build`: set-up, compile, test suite; `runtime`: what ships).
# 4. Runs the README's Docker lines with podman (the `docker` word replaced by this script's
#    podman, the data path and dataset list by this run's): `table tab:fair-vlad` on the built-in
#    benchmark, a prepared dataset mounted read-only, `verify --no-run`, `paper --no-run`. There are
#    no real datasets here: the prepared dataset is imported (`data import`, in the container) from
#    meshes of Debian's CGAL demo data (libcgal-demo).
# 5. Checks that the container's tab_fair_vlad.tex equals the host build's (header comments aside)
#    and prints the image sizes and each step's wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

keep=0
build=1
prepare_only=0
for arg in "$@"; do
  case "$arg" in
    --keep) keep=1 ;;
    --no-build) build=0 ;;
    --prepare-only) prepare_only=1 ;;
    *) echo "container-check: unknown option '$arg' (expected --keep, --no-build, --prepare-only)" >&2; exit 2 ;;
  esac
done
[[ $(id -u) -eq 0 ]] || { echo "container-check: needs root (rootful podman, apt-get, debootstrap)" >&2; exit 2; }
host_cli=$repo/build/paper_repro/paper_repro
[[ $prepare_only -eq 1 || -x $host_cli ]] || { echo "container-check: $host_cli not found: run scripts/build.sh first" >&2; exit 2; }

image=paper_repro
base=docker.io/library/debian:bookworm
# Rootful podman as it works on these machines: runc (crun is not installed), cgroupfs (no systemd).
podman() { command podman --runtime /usr/sbin/runc --cgroup-manager=cgroupfs "$@"; }

work=$(mktemp -d /var/tmp/paper_repro-container-check.XXXXXX)
cleanup() {
  if [[ $keep -eq 1 ]]; then
    echo "container-check: scratch kept in $work" >&2
  else
    # Files written by the container are root's, like this script.
    rm -rf "$work"
  fi
}
trap cleanup EXIT

timings=()
step() {  # step NAME COMMAND...: runs COMMAND, prints and records its wall time
  local name=$1
  shift
  echo "container-check: == $name" >&2
  local start end
  start=$(date +%s.%N)
  "$@"
  end=$(date +%s.%N)
  local seconds
  seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  timings+=("$(printf '%-44s %9s s' "$name" "$seconds")")
  echo "container-check: $name: ${seconds} s" >&2
}

# --- 1. podman, runc, debootstrap; containers.conf
install_tools() {
  local missing=()
  for p in podman runc debootstrap; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [[ ${#missing[@]} -gt 0 ]]; then
    echo "container-check: installing ${missing[*]}" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" > "$work/apt.log" 2>&1 ||
      { apt-get update -q > /dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"; }
  fi
  if [[ ! -e /etc/containers/containers.conf ]]; then
    mkdir -p /etc/containers
    printf '%s\n' '# Written by paper_repro scripts/container-check.sh: no default ulimits requested from the host.' \
      '[containers]' 'default_ulimits = []' > /etc/containers/containers.conf
    echo "container-check: wrote /etc/containers/containers.conf (default_ulimits = [])" >&2
  fi
}

# --- 2. the base image
# The Debian apt sources of this machine: the deb822 stanzas and one-line entries for bookworm,
# bookworm-updates and bookworm-security, from /etc/apt/sources.list.d/ (then /etc/apt/sources.list).
debian_sources() {
  local files=()
  shopt -s nullglob
  files=(/etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list)
  shopt -u nullglob
  [[ -f /etc/apt/sources.list ]] && files+=(/etc/apt/sources.list)
  local f
  for f in "${files[@]}"; do
    case "$f" in
      *.sources)
        # Whole stanzas (blank-line separated) of type deb whose suites are bookworm*.
        awk 'BEGIN { RS = ""; ORS = "\n\n" }
             /(^|\n)Types:[^\n]*[[:space:]]deb([[:space:]]|$)|(^|\n)Types:[ ]*deb([[:space:]]|$)/ &&
             /(^|\n)Suites:[^\n]*[[:space:]]bookworm(-updates|-security)?([[:space:]]|$)/ &&
             !/(^|\n)Enabled:[ ]*no/ { print }' "$f" ;;
      *) grep -E '^[[:space:]]*deb[[:space:]]+(\[[^]]*\][[:space:]]+)?[^[:space:]]+[[:space:]]+bookworm(-updates|-security)?[[:space:]]' "$f" || true ;;
    esac
  done
}
# The mirror of the bookworm suite itself: the first URI of a stanza or line that lists it.
debian_mirror() {
  debian_sources | awk '
    /^deb[[:space:]]/ { sub(/\[[^]]*\][[:space:]]*/, ""); if ($3 == "bookworm") { print $2; exit } next }
    /^URIs:/ { uri = $2 }
    /^Suites:/ { for (i = 2; i <= NF; i++) if ($i == "bookworm") { print uri; exit } }'
}
make_base_image() {
  if podman image exists "$base"; then
    echo "container-check: $base exists" >&2
    return
  fi
  local mirror
  mirror=$(debian_mirror)
  [[ -n $mirror ]] || { echo "container-check: no bookworm mirror in /etc/apt/sources.list.d/ or /etc/apt/sources.list" >&2; exit 1; }
  echo "container-check: debootstrap --variant=minbase bookworm from $mirror" >&2
  local rootfs=$work/rootfs
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" > "$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log" >&2; echo "container-check: debootstrap failed (log above)" >&2; exit 1; }
  # The image's apt sources are this machine's Debian ones (updates and security included), as in
  # Debian's own image, instead of debootstrap's single-suite sources.list.
  rm -f "$rootfs/etc/apt/sources.list"
  if debian_sources | grep -q '^Types:'; then
    debian_sources | grep -v '^deb[[:space:]]' > "$rootfs/etc/apt/sources.list.d/debian.sources"
  fi
  debian_sources | grep '^deb[[:space:]]' > "$rootfs/etc/apt/sources.list.d/debian.list" || rm -f "$rootfs/etc/apt/sources.list.d/debian.list"
  rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
  tar -C "$rootfs" --numeric-owner -cf - . |
    podman import -q --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
      --change 'CMD ["bash"]' - "$base" > /dev/null
  rm -rf "$rootfs"
  echo "container-check: imported $base" >&2
}

# --- 3. the image: the commit and dirty flag go in as build arguments (the context has no .git)
commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
if [[ $commit == unknown ]]; then
  dirty=unknown
elif [[ -n $(git status --porcelain --untracked-files=no) ]]; then
  dirty=true
else
  dirty=false
fi
build_image() {
  nice -n 10 podman build --pull=never --network host --build-arg PR_GIT_COMMIT="$commit" \
    --build-arg PR_GIT_DIRTY="$dirty" -t "$image" . 2>&1 | tee "$work/build.log" | grep -E '^(STEP|COMMIT|Successfully)|^[0-9]+% tests|tests passed|FAILED|rror' >&2
  [[ ${PIPESTATUS[0]} -eq 0 ]] || { tail -40 "$work/build.log" >&2; echo "container-check: podman build failed (log above)" >&2; exit 1; }
  # The build stage under its own name, for its size (every step is cached by now).
  podman build --pull=never --network host --build-arg PR_GIT_COMMIT="$commit" --build-arg PR_GIT_DIRTY="$dirty" \
    --target build -t "$image-build" . > "$work/build-stage.log" 2>&1
}

# --- 4. the README's Docker lines, run with podman
# The README's ```sh block of the Docker section, continuation lines joined.
readme_docker_lines() {
  awk '/^## Docker/ { section = 1; next } /^## / { section = 0 }
       section && /^```sh/ { block = 1; next } section && block && /^```/ { exit } block { print }' README.md |
    sed -e ':join' -e '/\\$/N; s/\\\n[[:space:]]*/ /; t join'
}
readme_line() {  # readme_line REGEX: the one README `docker run` line that matches REGEX
  local lines
  lines=$(readme_docker_lines | grep -E '^docker run ' | grep -E -- "$1" || true)
  [[ $(grep -c . <<< "$lines") -eq 1 ]] ||
    { echo "container-check: expected one README 'docker run' line with '$1', found: ${lines:-none}" >&2; exit 1; }
  echo "$lines"
}
run_readme_line() {  # run_readme_line REGEX [SED-EXPRESSION...]
  local line
  line=$(readme_line "$1")
  shift
  for expression in "$@"; do line=$(sed -e "$expression" <<< "$line"); done
  line="podman run --network none ${line#docker run }"
  echo "container-check: \$ $line" >&2
  (cd "$work" && eval "$line")
}
data=$work/data
to_local_data=("s|/path/to/prepared/data|$data|" "s|--datasets faust_reg,tosca|--datasets cgal_demo|")

# A small dataset of real scanned meshes: pairs of Debian's CGAL demo meshes (the same object at
# two resolutions or two scans), labelled by object.
import_cgal_demo() {
  local tarball=/usr/share/doc/libcgal-dev/data.tar.gz
  [[ -f $tarball ]] || { echo "container-check: $tarball not found (apt-get install libcgal-demo)" >&2; exit 1; }
  mkdir -p "$work/cgal" "$work/meshes" "$data"
  tar -xzf "$tarball" -C "$work/cgal" data/meshes
  local pairs=(anchor.off:anchor_1.off anchor_dense.off:anchor_2.off bear.off:bear_1.off bear_bis.off:bear_2.off
               elephant.off:elephant_1.off elephant-with-holes.off:elephant_2.off)
  for pair in "${pairs[@]}"; do cp "$work/cgal/data/meshes/${pair%%:*}" "$work/meshes/${pair##*:}"; done
  echo "container-check: \$ podman run ... paper_repro data import cgal_demo --dir /meshes (read-only)" >&2
  podman run --rm --network none -v "$work/meshes:/meshes:ro" -v "$data:/data" "$image" \
    data import cgal_demo --dir /meshes --label-regex '^([a-z]+)_[0-9]+$'
}

# --- 5. the same tables from the host's build
host_table() {  # host_table NAME [TABLE-OPTIONS...]: tab:fair-vlad by the host build into $work/host-NAME
  local name=$1
  shift
  "$host_cli" --quiet --data-root "$data" --cache-dir "$work/host-cache" --out "$work/host-$name" table tab:fair-vlad "$@"
}
keep_container_table() { cp "$work/results/tables/tab_fair_vlad.tex" "$work/container-$1.tex"; }
compare_tables() {  # compare_tables NAME: the container's and the host's tab_fair_vlad.tex, header comments aside
  local container_tex=$work/container-$1.tex host_tex=$work/host-$1/tables/tab_fair_vlad.tex
  if diff <(grep -v '^%' "$container_tex") <(grep -v '^%' "$host_tex") > "$work/table-$1.diff"; then
    echo "container-check: tab_fair_vlad.tex ($1): container equals host ($(grep -vc '^%' "$host_tex") lines, header comments aside)" >&2
  else
    cat "$work/table-$1.diff" >&2
    echo "container-check: tab_fair_vlad.tex ($1) differs between container and host (diff above)" >&2
    exit 1
  fi
}
expect_file() { [[ -s $work/$1 ]] || { echo "container-check: $1 was not written" >&2; exit 1; }; }

step "install podman runc debootstrap" install_tools
step "base image $base" make_base_image
[[ $prepare_only -eq 0 ]] || exit 0
mkdir -p "$work/results" "$work/cache"  # podman, unlike docker, does not create missing mount sources
if [[ $build -eq 1 ]]; then step "podman build (both stages, tests)" build_image; fi
step "table tab:fair-vlad (built-in benchmark)" run_readme_line 'paper_repro table tab:fair-vlad$'
keep_container_table builtin
step "host: table tab:fair-vlad (built-in)" host_table builtin
compare_tables builtin
step "data import cgal_demo (CGAL demo meshes)" import_cgal_demo
step "table tab:fair-vlad --datasets (data :ro)" run_readme_line 'paper_repro table tab:fair-vlad --datasets' \
  "${to_local_data[@]}"
keep_container_table cgal_demo
step "host: table tab:fair-vlad (cgal_demo)" host_table cgal_demo --datasets cgal_demo
compare_tables cgal_demo
step "verify --no-run" run_readme_line 'paper_repro verify --no-run' "${to_local_data[@]}"
expect_file results/verify.md
step "paper --no-run" run_readme_line 'paper_repro paper --no-run'
expect_file results/paper/paper.pdf

echo
echo "container-check: image sizes"
podman image ls --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep -E "/$image(-build)?:" || true
for name in "$image" "$image-build"; do
  if podman image exists "$name"; then
    printf '  %-16s %6.2f GB\n' "$name" "$(podman image inspect "$name" --format '{{.Size}}' | awk '{ print $1 / 1e9 }')"
  fi
done
echo "container-check: wall time per step"
printf '  %s\n' "${timings[@]}"
echo "container-check: ok"
