#!/usr/bin/env bash
# usar_trials --record: a recorded lockstep trial gives the same CSV as the same trial
# unrecorded (the recorder is one more reader; nothing of it reaches the barrier), and its
# recording, <out>/trials/<trial>.mcap, opens in @mcap/core with every schema, every sample
# decoded and no sequence gap. The control: the unrecorded run writes no .mcap.
set -euo pipefail
bin="$1" out="$2" domain="$3"
here="$(cd "$(dirname "$0")" && pwd)"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
cat > "$out/study.yaml" <<YAML
description: "recording check: one 10 % world, the blending system (every process), 40 sim seconds"
coverage_levels: [0.10]
worlds_per_level: 1
candidates_per_level: 3
control_systems: [blending]
robots: [3]
duration_s: 40
halt_coverage: 0.99
sample_period_s: 20
parallel: 1
trial_timeout_s: 120
operator: $here/../../trials/config/operator.yaml
profile: thesis_lockstep
YAML
"$bin/usar_trials" --study "$out/study.yaml" --out "$out/plain" --domains "$domain" > "$out/plain.log" 2>&1 ||
  fail "the unrecorded study failed: $(tail -20 "$out/plain.log")"
"$bin/usar_trials" --study "$out/study.yaml" --out "$out/recorded" --domains "$domain" --record --keep-logs > "$out/recorded.log" 2>&1 ||
  fail "the recorded study failed: $(tail -20 "$out/recorded.log"; cat "$out"/recorded/logs/*/recorder.log 2>/dev/null)"
shopt -s nullglob
plain_mcaps=("$out"/plain/trials/*.mcap)
[ "${#plain_mcaps[@]}" -eq 0 ] || fail "an unrecorded study wrote ${plain_mcaps[*]}"
n=0
for a in "$out"/plain/trials/*.csv; do
  b="$out/recorded/trials/$(basename "$a")"
  [ -f "$b" ] || fail "the recorded run has no $(basename "$a")"
  grep -q 'failed=0' "$a" && grep -q 'failed=0' "$b" ||
    fail "a trial failed: $(grep -h '^#' "$a" "$b"); $(tail -5 "$out"/*.log)"
  diff <(grep -v '^#' "$a") <(grep -v '^#' "$b") || fail "recording changed the trial's CSV $(basename "$a") (above: < unrecorded, > recorded)"
  mcap="${b%.csv}.mcap"
  [ -f "$mcap" ] || fail "no recording $mcap"
  "$bin/usar_mcap_inspect" "$mcap" > "$out/inspect.json" || fail "the recording does not open or decode: $(cat "$out/inspect.json")"
  python3 - "$out/inspect.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
# The clock is best effort (docs/topics.md: informational) in every profile: DDS may drop a
# sample of it before any reader, so a gap there is not the recorder's. Every other stream of a
# lockstep trial is reliable.
gaps = {t: v["gaps"] for t, v in j["topics"].items() if v["gaps"] and t != "rt/usar/clock"}
assert not gaps, f"sequence gaps: {gaps}; {json.dumps(j, indent=1)}"
for t in ["rt/usar/sensors", "rt/usar/cmd_vel", "rt/usar/status", "rt/usar/lockstep/ready", "rt/usar/alerts/progress"]:
    assert j["topics"].get(t, {}).get("messages", 0) > 0, f"{t} not recorded: {sorted(j['topics'])}"
assert j["sim_seconds"] >= 39, f"{j['sim_seconds']} s of sim time recorded, expected the trial's 40"
clock_gaps = j["topics"].get("rt/usar/clock", {}).get("gaps", 0)
print(f"[ measured ] {j['messages']} messages, {j['bytes']} bytes, {j['sim_seconds']} s sim, "
      f"no gap on reliable streams, {clock_gaps} on the best-effort clock")
PY
  n=$((n + 1))
done
[ "$n" -eq 1 ] || fail "expected 1 trial, found $n"
echo "recorded trial: same CSV as unrecorded, recording complete"
