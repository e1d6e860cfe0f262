#!/usr/bin/env bash
# Alert precision and recall against ground truth over several lockstep runs
# of generated worlds (docs/intervention.md, "Measuring alerts").
#
#   trials/measure_alerts.sh [--domain D] [--seeds "1 2 3"] [--sim-seconds S] [--drive | --controllers]
#                            [--kind stuck] [--set key=value]...
#
# --drive (default): the robots are driven by usar_alert_score's blind random
# driver; --controllers: by usar_controller (the autonomous explore behaviour).
# Every --set is passed to every process (e.g. a recogniser parameter).
# Prints each run's SCORE line and the totals. Needs a build in build/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
domain=120
seeds="1 2 3"
sim_seconds=300
mode=drive
kind=stuck
sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --domain) domain="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --sim-seconds) sim_seconds="$2"; shift 2 ;;
    --drive) mode=drive; shift ;;
    --controllers) mode=controllers; shift ;;
    --kind) kind="$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
totals="$work/totals"
: > "$totals"
for seed in $seeds; do
  run="$work/seed$seed"
  mkdir -p "$run"
  common=(--profile lockstep --domain "$domain" --set "world.generator.seed=$seed"
          --set "sim.clock.max_duration_s=$sim_seconds" --set "intervention.journal_path=$run/alerts.journal"
          "${sets[@]}")
  pids=()
  "$bin/usar_intervention" "${common[@]}" > "$run/intervention.log" 2>&1 & pids+=($!)
  if [ "$mode" = drive ]; then
    "$bin/usar_alert_score" --kind "$kind" --drive --skip 15 "${common[@]}" > "$run/score.log" 2>&1 & score=$!
  else
    "$bin/usar_alert_score" --kind "$kind" --skip 15 "${common[@]}" > "$run/score.log" 2>&1 & score=$!
    "$bin/usar_controller" "${common[@]}" --robots robot_1,robot_2,robot_3 > "$run/controller.log" 2>&1 & pids+=($!)
  fi
  sleep 2
  # In lockstep the sim runs as fast as the robots answer; it ends at max_duration_s.
  "$bin/usar_sim" "${common[@]}" > "$run/sim.log" 2>&1 || { echo "seed $seed: the simulation failed:"; cat "$run/sim.log"; }
  sleep 1
  kill -INT "$score"; wait "$score" || true
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  pids=()
  echo "seed $seed: $(grep -v '^SCORE' "$run/score.log" | sed -n 2p)"
  grep -E '^  (missed|late|false alarm)' "$run/score.log" || true
  grep '^SCORE' "$run/score.log" >> "$totals"
done
awk '{ for (i = 2; i <= NF; i++) { split($i, kv, "="); if (kv[1] != "recogniser") s[substr($2, 12) " " kv[1]] += kv[2]; names[substr($2, 12)] = 1 } }
     END { for (n in names) {
             e = s[n " episodes"]; d = s[n " detected"]; a = s[n " alerts"]; t = s[n " true"];
             printf "TOTAL %s: wedged episodes %d, detected %d (recall %.3f, %d within 2 s); alerts %d, true %d (precision %.3f)\n",
                    n, e, d, e ? d / e : 1, s[n " timely"], a, t, a ? t / a : 1 } }' "$totals"
