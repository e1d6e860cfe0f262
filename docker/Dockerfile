# USAR Teleautonomy container image: a build stage and a slim runtime stage.
# Both install from the project's one package list (deps/debian-packages.txt)
# through `./usar packages ROLES`, so the image and `./usar setup` never drift.
#
#   docker build -f docker/Dockerfile -t usar-teleautonomy .
#   docker compose -f docker/docker-compose.yml up
# Where the runtime stage's /opt/usar comes from: "build" (compiled here, the default) or
# "prebuilt" (`./usar image --from-build`: the install tree of the host's own build, given as the
# build context usar-prebuilt; the build stage is then skipped).
# With podman give it explicitly (docker/image.sh does: --build-arg USAR_BINARIES=build): buildah 1.28
# skips a stage that a FROM names only through an ARG's default, then looks "build" up as an image
# ("short-name did not resolve"; containers/buildah#4312).
ARG USAR_BINARIES=build

FROM debian:bookworm AS build
ARG DEBIAN_FRONTEND=noninteractive
# The tree sits at /work/src and builds in /work/src/build, the layout of a worktree under
# /work, so that a compiler cache shared with the host (ccache base_dir=/work) finds its keys.
WORKDIR /work/src
COPY usar deps/debian-packages.txt /work/src/
RUN mkdir -p deps && mv debian-packages.txt deps/ \
 && apt-get update \
 && apt-get install -y --no-install-recommends $(./usar packages build,node) \
 && rm -rf /var/lib/apt/lists/*
# With the host's ccache bound (docker/image.sh), the packages that ship headers move to the host's
# versions where the mirror has them, so that the host's cache keys can match (match-host-packages.sh).
ARG USAR_HOST_PACKAGES=""
COPY docker/match-host-packages.sh /work/src/docker/
RUN if [ -n "$USAR_HOST_PACKAGES" ]; then docker/match-host-packages.sh "$USAR_HOST_PACKAGES"; fi
COPY . /work/src
# ccache: a cache mount kept by the builder between builds (docker BuildKit, podman), or the
# host's own cache when docker/image.sh bind-mounts it (podman build --volume) and names it here.
# USAR_CCACHE=off compiles without it, as on a fresh machine (./usar image --fresh).
# This build's own hits and misses go to a stats log (a shared cache's counters are not zeroed).
# ccache keys include the locale variables (LANG, LC_*): USAR_CCACHE_LOCALE sets them as the host's
# builds had them (docker/image.sh passes the host's).
ARG USAR_CCACHE_DIR=/ccache
ARG USAR_CCACHE=on
ARG USAR_CCACHE_LOCALE="LANG=C.UTF-8"
# npm ci (the console's packages) trusts this CA bundle too, when given: docker/image.sh mounts the
# host's, which holds the CA of a TLS-inspecting proxy (else: SELF_SIGNED_CERT_IN_CHAIN).
ARG USAR_EXTRA_CA=""
RUN --mount=type=cache,id=usar-ccache,target=/ccache \
    export CCACHE_DIR="$USAR_CCACHE_DIR" CCACHE_BASEDIR=/work CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=20G \
           CCACHE_STATSLOG=/tmp/usar-ccache-stats.log \
 && for kv in $USAR_CCACHE_LOCALE; do export "$kv"; done \
 && if [ "$USAR_CCACHE" = off ]; then export CCACHE_DISABLE=1; fi \
 && if [ -n "$USAR_EXTRA_CA" ]; then export NODE_EXTRA_CA_CERTS="$USAR_EXTRA_CA"; fi \
 && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DUSAR_WERROR=ON \
          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache \
 && cmake --build build --parallel "$(nproc)" --target usar_runtime \
 && cmake --install build --prefix /opt/usar \
 && if [ "$USAR_CCACHE" = off ]; then echo "ccache: off"; \
    elif [ -f /tmp/usar-ccache-stats.log ]; then ccache --show-log-stats | sed -n '1,8p'; fi \
 && rm -f /tmp/usar-ccache-stats.log

FROM scratch AS prebuilt
COPY --from=usar-prebuilt . /opt/usar/

FROM ${USAR_BINARIES} AS binaries

FROM debian:bookworm-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
COPY usar deps/debian-packages.txt /tmp/usar/
RUN mkdir -p /tmp/usar/deps && mv /tmp/usar/debian-packages.txt /tmp/usar/deps/ \
 && apt-get update \
 && apt-get install -y --no-install-recommends $(/tmp/usar/usar packages runtime) \
 && rm -rf /var/lib/apt/lists/* /tmp/usar \
 && useradd --system --create-home --home-dir /var/lib/usar --shell /usr/sbin/nologin usar \
 && mkdir -p /var/lib/usar/results && chown -R usar:usar /var/lib/usar
COPY --from=binaries /opt/usar /opt/usar
ENV PATH=/opt/usar/bin:$PATH \
    USAR_CONFIG_DIR=/opt/usar/share/usar/config \
    USAR_WEB_ROOT=/opt/usar/share/usar/web \
    USAR_PROFILE=default
USER usar
WORKDIR /var/lib/usar
EXPOSE 8080 8765
ENTRYPOINT ["/opt/usar/bin/usar-entrypoint"]
CMD ["usar_launch", "default"]
