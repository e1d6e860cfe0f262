#!/usr/bin/env bash
# ./usar image: build the container image (docker/Dockerfile) with docker when a
# Docker engine answers, else with podman. With podman it first does, only when
# missing, the setup this machine kind needs (docs/deployment.md, "Building the image here"):
#   - Debian's podman, runc, debootstrap, podman-compose (role "image" of deps/debian-packages.txt);
#   - /etc/containers/containers.conf: [containers] default_ulimits = [] (the sandbox forbids
#     raising RLIMIT_NOFILE) and [engine] runtime = "runc" (crun: no cgroups in hybrid mode);
#   - the Dockerfile's base images (FROM debian:bookworm, debian:bookworm-slim), made locally
#     with debootstrap --variant=minbase from the host's Debian mirror and `podman import`
#     (no image registry is reachable here).
# Idempotent: each step says whether it did something. Prints the image sizes at the end.
#
#   docker/image.sh [--tag NAME] [--no-ccache] [--fresh] [--engine docker|podman] [--from-build]
#     --from-build: the runtime stage takes the install tree of the host's build (build/, target
#     usar_runtime, built here first) instead of compiling in the build stage: minutes, not an hour.
#     --fresh: as on a fresh machine: no layer of an earlier build reused (build --no-cache) and
#     the compiler cache off (every file compiled).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TAG="usar-teleautonomy:latest"
ENGINE=""
USE_CCACHE=1
FRESH=0
FROM_BUILD=""
while [ $# -gt 0 ]; do
  case "$1" in
    --from-build) FROM_BUILD="${USAR_BUILD_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build}"; shift ;;
    --tag) TAG="$2"; shift 2 ;;
    --engine) ENGINE="$2"; shift 2 ;;
    --no-ccache) USE_CCACHE=0; shift ;;
    --fresh) FRESH=1; USE_CCACHE=0; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "image.sh: unknown argument '$1' (allowed: --tag NAME, --engine docker|podman, --no-ccache, --fresh, --from-build)" >&2; exit 2 ;;
  esac
done

# shellcheck source=docker/engine.sh
. "$ROOT/docker/engine.sh"

t0=$(date +%s)
step() { printf '[image %4ds] %s\n' "$(( $(date +%s) - t0 ))" "$*"; }

[ -n "$ENGINE" ] || ENGINE="$(usar_engine_detect)"
usar_engine_select "$ENGINE"
step "engine: $ENGINE"

if [ "$ENGINE" = podman ]; then
  usar_podman_setup step
fi

# The base images the Dockerfile names (every FROM that is not a build stage of its own).
mapfile -t bases < <(awk 'toupper($1) == "FROM" { from[$2] = 1; if (toupper($3) == "AS") stage[$4] = 1 }
                         END { for (f in from) if (!(f in stage) && f != "scratch" && f !~ /^\$/) print f }' \
                         "$ROOT/docker/Dockerfile" | sort)
for base in "${bases[@]}"; do
  if usar_engine image inspect "$base" >/dev/null 2>&1; then
    step "base image $base: present"
  elif [ "$ENGINE" = podman ]; then
    usar_podman_make_base "$base" step
  else
    step "base image $base: missing, docker build will pull it"
  fi
done

build_args=()
if [ "$ENGINE" = podman ] && [ "$USE_CCACHE" = 1 ] && [ -z "$FROM_BUILD" ]; then
  # podman can bind-mount a host directory into the build's RUN steps: the build stage's
  # compiler then shares the host's ccache (its paths mirror a worktree under /work, so the
  # keys match: base_dir=/work, hash_dir=false). docker uses the Dockerfile's cache mount.
  host_ccache="$(ccache -k cache_dir 2>/dev/null || true)"
  if [ -n "$host_ccache" ] && [ -d "$host_ccache" ]; then
    # and the build stage takes the host's versions of the packages that ship headers (every
    # header is in the cache key; docker/match-host-packages.sh)
    build_args+=(--volume "$host_ccache:/ccache-host" --build-arg "USAR_CCACHE_DIR=/ccache-host"
                 --build-arg "USAR_HOST_PACKAGES=$(dpkg-query -W -f '${Package}=${Version} ')"
                 --build-arg "USAR_CCACHE_LOCALE=$(env | grep -E '^(LANG|LC_ALL|LC_CTYPE|LC_MESSAGES)=.' | tr '\n' ' ')")
    step "compiler cache: the host's ccache ($host_ccache); header packages at the host's versions"
  fi
fi

# npm in the build stage reaches its registry through whatever TLS-inspecting proxy the host uses:
# it trusts the host's CA bundle (podman mounts it into the RUN steps; with docker, not needed
# unless such a proxy is there: pass the bundle the same way with a BuildKit secret).
host_ca=/etc/ssl/certs/ca-certificates.crt
if [ "$ENGINE" = podman ] && [ -f "$host_ca" ]; then
  build_args+=(--volume "$host_ca:/usr/local/share/usar-host-ca.pem:ro" --build-arg USAR_EXTRA_CA=/usr/local/share/usar-host-ca.pem)
  step "npm in the build stage trusts the host's CA bundle ($host_ca)"
fi

if [ "$FRESH" = 1 ]; then
  [ -z "$FROM_BUILD" ] || { echo "image.sh: --fresh compiles in the image; --from-build does not" >&2; exit 2; }
  build_args+=(--no-cache --build-arg USAR_CCACHE=off)
  step "fresh: no cached layer, no compiler cache"
fi

cd "$ROOT"
if [ -n "$FROM_BUILD" ]; then
  [ -f "$FROM_BUILD/CMakeCache.txt" ] || { echo "image.sh: no build tree in $FROM_BUILD (./usar build first)" >&2; exit 1; }
  step "host build of usar_runtime in $FROM_BUILD (nice -n 10)"
  nice -n 10 cmake --build "$FROM_BUILD" -j2 --target usar_runtime >/dev/null
  prebuilt="$(mktemp -d /tmp/usar-prebuilt.XXXXXX)"
  trap 'rm -rf "$prebuilt"' EXIT
  cmake --install "$FROM_BUILD" --prefix "$prebuilt" >/dev/null
  build_args=(--build-context "usar-prebuilt=$prebuilt" --build-arg USAR_BINARIES=prebuilt)
  step "building $TAG from the host's install tree (the build stage is skipped)"
else
  # explicit: buildah skips the build stage when only the ARG's default names it (Dockerfile)
  build_args+=(--build-arg USAR_BINARIES=build)
  step "building $TAG (nice -n 10; the build stage compiles the target usar_runtime)"
fi
# The image's ID is written only when the build succeeded: a build that podman ends early (a
# signal) may still exit 0, and the tag would then name an older image.
iidfile="$(mktemp /tmp/usar-image-iid.XXXXXX)"
rm -f "$iidfile"
nice -n 10 "${USAR_ENGINE_CMD[@]}" build "${build_args[@]}" --iidfile "$iidfile" -f docker/Dockerfile -t "$TAG" --target runtime .
[ -s "$iidfile" ] || { rm -f "$iidfile"; echo "image.sh: the build of $TAG did not finish (no image ID written)" >&2; exit 1; }
step "built $TAG ($(cut -c1-19 "$iidfile"))"
rm -f "$iidfile"

usar_engine images --format '{{.Repository}}:{{.Tag}} {{.Size}}' \
  | awk -v tag="$TAG" '{ sub(/^localhost\//, "", $1); sub(/^docker.io\/library\//, "", $1) }
                       $1 == tag || $1 ~ /^debian:/ { printf "[image] size %-32s %s %s\n", $1, $2, $3 }'
step "done"
