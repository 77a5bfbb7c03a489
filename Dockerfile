# paper_repro in a Debian 12 image: the same set-up script as the README and CI, a Release build,
# the test suite, and paper_repro as the entrypoint.
#   docker build -t paper_repro .
#   docker run --rm -v "$PWD/results:/work/results" paper_repro all
#   docker run --rm -v /path/to/data:/data:ro -v "$PWD/results:/work/results" \
#       paper_repro --data-root /data table tab:fair-vlad --datasets faust_reg,tosca
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src/paper_repro
COPY scripts/setup-debian.sh scripts/setup-debian.sh
RUN bash scripts/setup-debian.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN bash scripts/build.sh && ctest --test-dir build --output-on-failure -j "$(nproc)"
ENV PAPER_REPRO_CACHE=/work/cache \
    PAPER_REPRO_DATA=/data \
    PAPER_REPRO_EXPERIMENTS=/src/paper_repro/experiments
WORKDIR /work
ENTRYPOINT ["/src/paper_repro/build/paper_repro/paper_repro"]
CMD ["list"]
