#!/usr/bin/env bash
# ./usar faults [--minutes M] [--domain N]: the long fault-injection run (issue 21, item 5):
# the default profile under usar_launch, kill -9 of every service but the sim in turn (a fresh
# seeded random order per cycle) for M minutes while a scripted operator sends waypoints, checking
# after each restart that the other robots never stopped, a killed controller's robot safe-stopped
# at the command timeout and resumed, and every accepted command got exactly one reply. The short
# version (three kills) runs in ctest (integration_launcher_test).
set -euo pipefail
BUILD="${1:?build dir}"; ROOT="${2:?source dir}"; shift 2
minutes=5 domain=42
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="${2:?--minutes needs a number}"; shift 2 ;;
    --domain) domain="${2:?--domain needs a number}"; shift 2 ;;
    *) echo "usage: ./usar faults [--minutes M] [--domain N]" >&2; exit 2 ;;
  esac
done
[ "$domain" != 0 ] || { echo "faults: use a domain other than 0 (it kills processes on that domain)" >&2; exit 2; }
export USAR_FAULT_MINUTES="$minutes" USAR_DOMAIN="$domain" USAR_SOURCE_DIR="$ROOT" USAR_BUILD_DIR="$BUILD"
cd "$BUILD"
exec "$BUILD/tests/integration_launcher_test" --gtest_filter='Supervised.FaultInjection*'
