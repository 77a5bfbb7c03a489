#!/usr/bin/env bash
# Runs the Dockerfile's steps, stage by stage, in this checkout on a Debian 12 host, as a container
# build would run them in the image. CI uses it because its machines have no container engine: the
# image's steps are still exercised on every change (scripts/container-check.sh builds the real
# image with podman).
#   RUN      runs with bash in the checkout; the Dockerfile keeps every RUN in the source folder, the
#            first stage's WORKDIR, which stands for the checkout (image-only clean-up of apt lists
#            is skipped). The runtime stage's package installation is then a no-op on a host that
#            has the build's packages, and still proves the derived list installs.
#            With PR_SUITE_ALREADY_RAN=1 (set by .ci/run right after the README's test command) the
#            test-suite step is skipped rather than run a second time on the same build tree.
#   ARG      exported with its default unless the environment sets it (as --build-arg would).
#   COPY     each source must exist: in the checkout, or with --from=<stage> under the source folder.
#   FROM, ENV, WORKDIR (other than for a RUN), ENTRYPOINT, CMD: no host effect; ENTRYPOINT's
#            program must exist.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
die() { echo "dockerfile-steps: Dockerfile: $*" >&2; exit 1; }

source_dir=""   # the first stage's WORKDIR: the checkout
workdir=""
stage=""
steps=0
copies=0
host_path() {  # an image path under the source folder (or relative to it) as a checkout path
  case "$1" in
    "$source_dir") echo "$repo" ;;
    "$source_dir"/*) echo "$repo/${1#"$source_dir"/}" ;;
    /*) return 1 ;;
    *) echo "$repo/$1" ;;
  esac
}
while IFS= read -r line; do
  read -r -a words <<< "$line"
  case "${words[0]:-}" in
    FROM)
      stage=${words[3]:-${words[1]}}
      [[ ${words[2]:-} == "" || ${words[2]^^} == AS ]] || die "unsupported FROM: $line"
      workdir="" ;;
    WORKDIR)
      workdir=${words[1]}
      [[ -n $source_dir ]] || source_dir=$workdir ;;
    ARG)
      name=${words[1]%%=*}
      default=""
      [[ ${words[1]} == *=* ]] && default=${words[1]#*=}
      [[ -n ${!name+set} ]] || export "$name=$default" ;;
    COPY)
      from=""
      args=("${words[@]:1}")
      if [[ ${args[0]} == --from=* ]]; then from=${args[0]#--from=}; args=("${args[@]:1}"); fi
      [[ ${#args[@]} -ge 2 ]] || die "COPY needs a source and a destination: $line"
      for src in "${args[@]:0:${#args[@]}-1}"; do
        if [[ -n $from ]]; then
          path=$(host_path "$src") || die "stage $stage: COPY --from=$from source outside $source_dir: $src"
        else
          path=$repo/$src
        fi
        [[ -e $path ]] || die "stage $stage: COPY source missing in the checkout: $src (${path#"$repo"/})"
        copies=$((copies + 1))
      done ;;
    RUN)
      [[ $workdir == "$source_dir" && -n $workdir ]] ||
        die "stage $stage: RUN outside the source folder $source_dir (WORKDIR '${workdir}'): $line"
      command=${line#RUN }
      command=${command// && rm -rf \/var\/lib\/apt\/lists\/\*/}
      steps=$((steps + 1))
      echo "dockerfile-steps: stage $stage, step $steps: $command" >&2
      if [[ ${PR_SUITE_ALREADY_RAN:-0} == 1 && $command == *"ctest --test-dir build"* ]]; then
        # CI has just run the same suite on the same build tree (the README's test command).
        echo "dockerfile-steps: stage $stage, step $steps: skipped, the suite already ran on this build (PR_SUITE_ALREADY_RAN=1)" >&2
      else
        bash -c "$command"
      fi ;;
    ENTRYPOINT)
      program=$(sed -n 's/^ENTRYPOINT \["\([^"]*\)".*/\1/p' <<< "$line")
      [[ -n $program ]] || die "ENTRYPOINT must be an exec form [\"program\", ...]: $line"
      path=$(host_path "$program") || die "ENTRYPOINT outside $source_dir: $program"
      [[ -x $path ]] || die "ENTRYPOINT program missing in the checkout: ${path#"$repo"/}" ;;
    ENV|CMD|"") ;;
    *) die "unsupported line (keep each step on one line): $line" ;;
  esac
done < <(sed -e '/^[[:space:]]*#/d' Dockerfile | sed -e ':join' -e '/\\$/N; s/\\\n//; t join')  # comments out, continuations joined
[[ $steps -gt 0 ]] || die "no RUN step"
echo "dockerfile-steps: $steps RUN steps passed, $copies COPY sources present" >&2
