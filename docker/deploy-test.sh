#!/usr/bin/env bash
# ./usar deploy-test: the compose stack for real, checked from the host (docs/deployment.md).
#   0. the image holds no toolchain, runs as usar, its programs find their config (image-check.sh);
#   1. up: docker/docker-compose.yml's services (not the optional discovery-server) from the
#      image ./usar image built, on a test DDS domain, non-default ports and project name;
#   2. a @foxglove/ws-protocol client on the host sees the fleet and sends a waypoint, answered ACCEPTED;
#   3. cyclone_peer (a second DDS vendor, on the host) reads a status from the containers;
#   4. a controller container is frozen (SIGSTOP: the system's controller_offline alert), then
#      killed (SIGKILL) and comes back through its restart policy: its status again, its restart count;
#   5. down: the stack stops, no container of the project is left.
# Each step prints PASS/FAIL and its time; exits non-zero if any failed. With podman the stack
# runs under podman-compose (see docs/deployment.md for why not docker-compose); with a Docker
# engine, under docker-compose.
#
#   docker/deploy-test.sh [--domain N] [--project NAME] [--timeout S] [--keep]
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${USAR_BUILD_DIR:-$ROOT/build}"
DOMAIN=27            # the image engineer's test domain (base 1 + 26); never 0
PROJECT=usar-deploytest
TIMEOUT=90
KEEP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --domain) DOMAIN="$2"; shift 2 ;;
    --project) PROJECT="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --keep) KEEP=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "deploy-test.sh: unknown argument '$1' (allowed: --domain N, --project NAME, --timeout S, --keep)" >&2; exit 2 ;;
  esac
done
[ "$DOMAIN" != 0 ] || { echo "deploy-test.sh: --domain 0 is the production domain; use a test domain" >&2; exit 2; }

# shellcheck source=docker/engine.sh
. "$ROOT/docker/engine.sh"
ENGINE="$(usar_engine_detect)"
usar_engine_select "$ENGINE"
IMAGE="${USAR_IMAGE:-usar-teleautonomy:latest}"
COMPOSE_FILE="$ROOT/docker/docker-compose.yml"
if [ "$ENGINE" = podman ]; then
  COMPOSE=(podman-compose --podman-args "--runtime /usr/sbin/runc" -p "$PROJECT" -f "$COMPOSE_FILE")
else
  COMPOSE=(docker-compose -p "$PROJECT" -f "$COMPOSE_FILE")
fi

t0=$(date +%s.%N)
failed=0
elapsed() { awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%6.1f", b - a }'; }
pass() { printf '[deploy-test %s s] PASS %s\n' "$(elapsed)" "$*"; }
fail() { printf '[deploy-test %s s] FAIL %s\n' "$(elapsed)" "$*"; failed=1; }
info() { printf '[deploy-test %s s]      %s\n' "$(elapsed)" "$*"; }

WORK="$(mktemp -d /tmp/usar-deploytest.XXXXXX)"
LOGS="$WORK/logs"; mkdir -p "$LOGS"
down() {
  "${COMPOSE[@]}" down -v -t 10 >"$LOGS/down.log" 2>&1 || return 1
  # podman-compose 1.0.3 leaves the project's networks behind
  local net
  for net in $(usar_engine network ls --format '{{.Name}}' | grep "^${PROJECT}_" || true); do
    usar_engine network rm "$net" >>"$LOGS/down.log" 2>&1 || return 1
  done
}
# Each started container's log, with timestamps (`podman-compose logs` names every service of the
# file and gives up at the first one not started: the optional discovery-server).
service_logs() {
  local svc
  : >"$LOGS/services.log"
  for svc in "${SERVICES[@]}"; do
    { echo "==== usar-$svc"; usar_engine logs -t "usar-$svc" 2>&1 || true; } >>"$LOGS/services.log"
  done
}
cleanup() {
  local rc=$?
  if [ "$KEEP" = 0 ] && [ -n "${STACK_UP:-}" ]; then
    service_logs
    down || true
  fi
  echo "[deploy-test] logs in $LOGS"
  exit $rc
}
trap cleanup EXIT

# ---- what the host side needs: the image, cyclone_peer and the JS client's node_modules
usar_engine image inspect "$IMAGE" >/dev/null 2>&1 \
  || { fail "image $IMAGE is missing: run ./usar image first"; exit 1; }
# ---- 0. the image's contents (docker/image-check.sh, also ctest's deploy_image_test)
if "$ROOT/docker/image-check.sh" "$IMAGE" >"$LOGS/image-check.log" 2>&1; then
  pass "image contents: $(tail -1 "$LOGS/image-check.log" | sed 's/^PASS: //')"
else
  fail "image contents: $(grep -m1 FAIL "$LOGS/image-check.log" || tail -1 "$LOGS/image-check.log")"
fi
[ -f "$BUILD/CMakeCache.txt" ] || { fail "no build tree in $BUILD: run ./usar deploy-test (it configures one) or ./usar setup"; exit 1; }
nice -n 10 cmake --build "$BUILD" -j2 --target cyclone_peer usar_npm >"$LOGS/host-build.log" 2>&1 \
  || { fail "host build of cyclone_peer and usar_npm (see $LOGS/host-build.log)"; exit 1; }
info "engine $ENGINE, image $IMAGE, project $PROJECT, DDS domain $DOMAIN"

# ---- operator token, made by the image's own tool (no secret is committed)
chmod 1777 "$WORK"
TOKEN="$(usar_engine run --rm --network none -v "$WORK:/tokens" "$IMAGE" usar_bridge_token add /tokens/operator-tokens.yaml deploy-test 2>"$LOGS/token.log")" \
  || { fail "usar_bridge_token in the image (see $LOGS/token.log)"; exit 1; }

# Ports from the domain, as the JS tests do, so that parallel runs on other domains never collide.
FOXGLOVE_PORT=$((20000 + 2 * DOMAIN)); CONSOLE_PORT=$((FOXGLOVE_PORT + 1))
export USAR_IMAGE="$IMAGE" USAR_DOMAIN="$DOMAIN" USAR_TOKENS_FILE="$WORK/operator-tokens.yaml" \
       USAR_FOXGLOVE_PORT="$FOXGLOVE_PORT" USAR_CONSOLE_PORT="$CONSOLE_PORT"

# The default services: every one without a compose profile (podman-compose 1.0.3 ignores
# `profiles:`, so they are named).
mapfile -t SERVICES < <(python3 -c '
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
for name, svc in doc["services"].items():
    if not svc.get("profiles"):
        print(name)' "$COMPOSE_FILE")
mapfile -t ROBOTS < <(printf '%s\n' "${SERVICES[@]}" | sed -n 's/^robot-\([0-9]*\)$/robot_\1/p')

# ---- 1. up
left="$(usar_engine ps -a --format '{{.Names}}' | grep -c '^usar-' || true)"
[ "$left" = 0 ] || { info "containers of $PROJECT left from an earlier run: removing"; down || true; }
STACK_UP=1
if "${COMPOSE[@]}" up -d --no-build "${SERVICES[@]}" >"$LOGS/up.log" 2>&1; then
  running="$(usar_engine ps --format '{{.Names}}' | grep -c '^usar-' || true)"
  if [ "$running" -ge "${#SERVICES[@]}" ]; then pass "up: ${#SERVICES[@]} containers running (${SERVICES[*]})"
  else fail "up: $running of ${#SERVICES[@]} containers running (see $LOGS/up.log)"; fi
else
  fail "up (see $LOGS/up.log)"; exit 1
fi

export NODE_PATH="$BUILD/js/node_modules"
URL="ws://127.0.0.1:$FOXGLOVE_PORT"
# ---- 2. Foxglove client: the fleet and an accepted waypoint
if node "$ROOT/docker/deploy_client.cjs" fleet "$URL" "$TOKEN" "$(IFS=,; echo "${ROBOTS[*]}")" "$TIMEOUT" >"$LOGS/fleet.log" 2>&1; then
  pass "Foxglove client on the host: $(paste -sd' ' "$LOGS/fleet.log")"
else
  fail "Foxglove client: $(tail -1 "$LOGS/fleet.log")"
fi

# ---- 3. a Cyclone DDS peer on the host reads a status from the containers. Cyclone joins the
# compose network's bridge (its multicast discovery reaches the containers only there).
NET="$(usar_engine network ls --format '{{.Name}}' | grep -m1 "^${PROJECT}_" || true)"
IFACE="$(usar_engine network inspect "$NET" --format '{{.NetworkInterface}}' 2>/dev/null || true)"
if [ -z "$IFACE" ] || [ "$IFACE" = "<no value>" ]; then
  IFACE="$(usar_engine network inspect "$NET" 2>/dev/null | python3 -c 'import json,sys; d=json.load(sys.stdin)[0]; print(d.get("network_interface") or d.get("plugins",[{}])[0].get("bridge",""))' 2>/dev/null || true)"
fi
export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"$IFACE\"/></Interfaces></General></Domain></CycloneDDS>"
if USAR_DOMAIN="$DOMAIN" "$BUILD/bin/cyclone_peer" read-status "$TIMEOUT" >"$LOGS/cyclone.log" 2>&1; then
  pass "cyclone_peer on the host (interface $IFACE): $(head -1 "$LOGS/cyclone.log")"
else
  fail "cyclone_peer read no status on interface '$IFACE' (see $LOGS/cyclone.log)"
fi

# ---- 4. kill a controller container; its restart policy brings it back
# awk reads all its input: `grep -m1` quits at the first match, and printf's SIGPIPE then ended
# the script (exit 141 under pipefail, seen once here).
VICTIM_SVC="$(printf '%s\n' "${SERVICES[@]}" | awk '/^robot-/ && !n++')"
[ "${#ROBOTS[@]}" -lt 2 ] || VICTIM_SVC="robot-2"
VICTIM="usar-$VICTIM_SVC"; VICTIM_ROBOT="${VICTIM_SVC/-/_}"
before="$(usar_engine inspect --format '{{.RestartCount}}' "$VICTIM")"
# SIGKILL to the container's process from the host, as a crash would: `podman kill` (and
# `docker kill`) mark the container stopped by the user, and then no restart policy applies.
# SIGSTOP first, until the controller_offline alert: a restart here can take 0.46 s, less than
# the 1-s liveliness lease, and then no outage is left for liveliness to see (docs/deployment.md).
VICTIM_PID="$(usar_engine inspect --format '{{.State.Pid}}' "$VICTIM")"
if node "$ROOT/docker/deploy_client.cjs" restart "$URL" "$TOKEN" "$VICTIM_ROBOT" "$TIMEOUT" "$VICTIM_PID" \
     >"$LOGS/restart.log" 2>&1; then
  after="$(usar_engine inspect --format '{{.RestartCount}} {{.State.Status}}' "$VICTIM")"
  if [ "${after%% *}" -gt "$before" ]; then
    pass "kill -STOP, then -9 $VICTIM (pid $VICTIM_PID): controller_offline $(grep -o '^alert after [0-9.]* s' "$LOGS/restart.log" | cut -d' ' -f2-), status again $(grep -o '^back after [0-9.]* s' "$LOGS/restart.log" | cut -d' ' -f2-); restarts $before -> ${after}"
  else
    fail "kill $VICTIM: its status came back but the restart count is still $before ($after)"
  fi
else
  fail "kill -STOP, then -9 $VICTIM (pid $VICTIM_PID): $(tail -1 "$LOGS/restart.log")"
fi

# ---- 5. down: nothing of the project is left
if [ "$KEEP" = 1 ]; then
  info "--keep: the stack stays up (${COMPOSE[*]} down -v to stop it)"
else
  service_logs
  if down; then
    left="$(usar_engine ps -a --format '{{.Names}}' | grep -c '^usar-' || true)"
    nets="$(usar_engine network ls --format '{{.Name}}' | grep -c "^${PROJECT}_" || true)"
    if [ "$left" = 0 ] && [ "$nets" = 0 ]; then pass "down: no container or network of $PROJECT left"
    else fail "down: $left containers and $nets networks left"; fi
  else
    fail "down (see $LOGS/down.log)"
  fi
  STACK_UP=
fi

[ "$failed" = 0 ] && echo "[deploy-test] all steps passed in $(elapsed) s" || echo "[deploy-test] FAILED after $(elapsed) s"
exit "$failed"
