#!/usr/bin/env bash
# Runs the Dockerfile's RUN steps in order, in this checkout, as `docker build` would run them in
# the image (WORKDIR is the repository root here, COPY is the checkout itself). CI uses it because
# its machines have no Docker engine: the image's steps are still exercised on every change.
# Image-only clean-up (removing apt lists to shrink the image) is skipped on the host.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=0
while IFS= read -r line; do
  case "$line" in
    RUN\ *)
      command=${line#RUN }
      command=${command// && rm -rf \/var\/lib\/apt\/lists\/\*/}
      steps=$((steps + 1))
      echo "dockerfile-steps: step $steps: $command" >&2
      bash -c "$command"
      ;;
    ENV\ *|FROM\ *|WORKDIR\ *|COPY\ *|ENTRYPOINT\ *|CMD\ *|\#*|"") ;;
    *) echo "dockerfile-steps: Dockerfile: unsupported line (keep RUN steps on one line): $line" >&2; exit 1 ;;
  esac
done < <(sed -e ':join' -e '/\\$/N; s/\\\n//; t join' Dockerfile)  # continuation lines joined
[[ $steps -gt 0 ]] || { echo "dockerfile-steps: no RUN step in Dockerfile" >&2; exit 1; }
echo "dockerfile-steps: $steps RUN steps passed" >&2
