#!/usr/bin/env bash
# The runtime image's contents, checked in one container (seconds: ctest runs it as
# deploy_image_test; ./usar deploy-test runs it first):
#   - no compiler, Node, CMake, Java or fastddsgen on the PATH (docs/deployment.md);
#   - it runs as the user usar, and its programs find their configuration: `usar_config check
#     default` resolves the default profile from the installed files.
# Control: the same probe must find sh and every service program, so "absent" is not a broken probe.
# Exit 0 pass, 1 fail, 77 skipped (no container engine usable here, or no image: ./usar image).
#
#   docker/image-check.sh [IMAGE]      (default: $USAR_IMAGE, else usar-teleautonomy:latest)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
IMAGE="${1:-${USAR_IMAGE:-usar-teleautonomy:latest}}"
# shellcheck source=docker/engine.sh
. "$ROOT/docker/engine.sh"
ENGINE="$(usar_engine_detect)"
if [ "$ENGINE" = podman ] && { ! command -v podman >/dev/null 2>&1 || [ "$(id -u)" -ne 0 ]; }; then
  echo "SKIP: no Docker engine, and podman needs to be installed and run as root here"; exit 77
fi
usar_engine_select "$ENGINE"
usar_engine image inspect "$IMAGE" >/dev/null 2>&1 || { echo "SKIP: no image $IMAGE (./usar image)"; exit 77; }
id="$(usar_engine image inspect --format '{{.Id}}' "$IMAGE")"; id="${id#sha256:}"
echo "image $IMAGE (${id:0:12}, created $(usar_engine image inspect --format '{{.Created}}' "$IMAGE"))"

toolchain="gcc g++ cc c++ cpp clang clang-14 ld make cmake ccache node nodejs npm java javac fastddsgen"
expected="sh usar_sim usar_controller usar_intervention usar_bridge usar_bridge_token usar_launch usar_config usar_trials"
# One line per name: "NAME PATH" when found, "NAME -" when not; then the user and the config check.
out="$(usar_engine run --rm --network none --entrypoint /bin/sh "$IMAGE" -c '
  for c in '"$toolchain $expected"'; do printf "%s %s\n" "$c" "$(command -v "$c" || echo -)"; done
  echo "user $(id -un)"
  if usar_config check default >/tmp/config.out 2>&1; then echo "config ok"; else echo "config FAILED: $(tail -1 /tmp/config.out)"; fi')" \
  || { echo "FAIL: the container did not run: $out"; exit 1; }

failed=0
for c in $toolchain; do
  path="$(awk -v c="$c" '$1 == c { print $2 }' <<<"$out")"
  if [ "$path" != - ]; then echo "FAIL: $c is in the runtime image ($path)"; failed=1; fi
done
for c in $expected; do
  path="$(awk -v c="$c" '$1 == c { print $2 }' <<<"$out")"
  if [ -z "$path" ] || [ "$path" = - ]; then echo "FAIL: control: $c not found in the image (is the probe broken?)"; failed=1; fi
done
user="$(awk '$1 == "user" { print $2 }' <<<"$out")"
[ "$user" = usar ] || { echo "FAIL: the image runs as '$user', not usar"; failed=1; }
grep -qx 'config ok' <<<"$out" || { echo "FAIL: $(grep '^config' <<<"$out")"; failed=1; }

if [ "$failed" = 0 ]; then
  echo "PASS: no toolchain ($(wc -w <<<"$toolchain") names absent), programs present, user usar, default profile resolves"
fi
exit "$failed"
