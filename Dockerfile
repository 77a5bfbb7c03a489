# paper_repro in a Debian 12 image, in two stages:
#   build:   the set-up script of the README and CI (-dev packages), a Release build, the test suite,
#            and the list of runtime packages derived from the built binary (scripts/runtime-packages.sh);
#   runtime: Debian 12 with those packages (the binary's shared libraries) and the programs it runs
#            (Xvfb and Mesa for the figures, gnuplot, TeX for `paper`), the binary, the configs and
#            the paper source. Nothing of the build tree or the tests' scratch.
# The build context has no .git (see .dockerignore): the commit and dirty flag come in as build
# arguments and `paper_repro env` reports them as recorded at build time.
#   docker build --build-arg PR_GIT_COMMIT="$(git rev-parse HEAD)" \
#       --build-arg PR_GIT_DIRTY="$(git status --porcelain --untracked-files=no | grep -q . && echo true || echo false)" \
#       -t paper_repro .
#   docker run --rm -v "$PWD/results:/work/results" -v "$PWD/cache:/work/cache" paper_repro table tab:fair-vlad
# Every RUN step runs in /src/paper_repro and also runs unchanged in a checkout on a Debian 12 host:
# scripts/dockerfile-steps.sh runs them there for CI, which has no container engine.
FROM docker.io/library/debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src/paper_repro
COPY scripts/setup-debian.sh scripts/setup-debian.sh
RUN bash scripts/setup-debian.sh && rm -rf /var/lib/apt/lists/*
COPY . .
ARG PR_GIT_COMMIT=
ARG PR_GIT_DIRTY=
RUN PR_CMAKE_ARGS="-DPR_GIT_COMMIT=$PR_GIT_COMMIT -DPR_GIT_DIRTY=$PR_GIT_DIRTY" bash scripts/build.sh
# The test suite's scratch (generated benchmarks, caches, temporary files) goes to one folder that
# the same step removes, so none of it stays in a layer.
RUN scratch=$(mktemp -d) && HOME=$scratch TMPDIR=$scratch XDG_CACHE_HOME=$scratch/cache ctest --test-dir build --output-on-failure -j "$(nproc)"; status=$?; rm -rf "$scratch" build/test-scratch; exit $status
RUN bash scripts/runtime-packages.sh build/paper_repro/paper_repro > build/runtime-packages.txt

FROM docker.io/library/debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src/paper_repro
COPY --from=build /src/paper_repro/scripts/setup-debian.sh scripts/setup-debian.sh
COPY --from=build /src/paper_repro/build/runtime-packages.txt build/runtime-packages.txt
# The binary's shared libraries (derived from it in the build stage) and what it starts or loads at
# run time, which ldd cannot see: Xvfb and Mesa's GLX (llvmpipe, loaded by libglvnd) for the Open3D
# renders, gnuplot for the plots, latexmk and TeX for `paper` (as in scripts/setup-debian.sh).
RUN bash scripts/setup-debian.sh build/runtime-packages.txt xvfb libgl1-mesa-dri libglx-mesa0 gnuplot-nox latexmk texlive-latex-recommended texlive-latex-extra && rm -rf /var/lib/apt/lists/*
# The binary keeps its build path: it finds experiments/, paper/ and CITATION.cff beside it there.
COPY --from=build /src/paper_repro/build/paper_repro/paper_repro build/paper_repro/paper_repro
COPY --from=build /src/paper_repro/experiments experiments
COPY --from=build /src/paper_repro/paper paper
COPY --from=build /src/paper_repro/manifests manifests
COPY --from=build /src/paper_repro/CITATION.cff /src/paper_repro/LICENSE ./
RUN build/paper_repro/paper_repro --version && which Xvfb gnuplot latexmk
ENV PAPER_REPRO_CACHE=/work/cache \
    PAPER_REPRO_DATA=/data \
    PAPER_REPRO_EXPERIMENTS=/src/paper_repro/experiments
WORKDIR /work
ENTRYPOINT ["/src/paper_repro/build/paper_repro/paper_repro"]
CMD ["list"]
