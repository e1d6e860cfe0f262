#!/bin/sh
# bench-smoke: `loop --robots 3 --seconds 2` runs (exit 0) and its result lines parse: each phase
# has samples and numbers p50 <= p99 <= max. No timing is asserted (the machine is shared).
# Usage: loop_smoke.sh PATH_TO_LOOP   (USAR_DOMAIN set by ctest)
set -u
loop="$1"
out="${TMPDIR:-/tmp}/loop-smoke-${USAR_DOMAIN:-x}.txt"
if ! "$loop" --robots 3 --seconds 2 > "$out" 2>&1; then
  cat "$out"; echo "FAIL: loop exited non-zero"; exit 1
fi
cat "$out"
phases="system raw"
command -v ddsperf > /dev/null 2>&1 && phases="$phases ddsperf"
for phase in $phases; do
  awk -v phase="$phase" '
    $1 == "result" && $2 == phase {
      for (i = 3; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
      if (v["robots"] != 3) { print "FAIL: " phase ": robots=" v["robots"]; exit 1 }
      if (v["n"] + 0 < 1) { print "FAIL: " phase ": no samples"; exit 1 }
      if (v["p50_ms"] !~ /^[0-9.]+$/ || v["p99_ms"] !~ /^[0-9.]+$/ || v["max_ms"] !~ /^[0-9.]+$/) { print "FAIL: " phase ": not numbers"; exit 1 }
      if (!(v["p50_ms"] + 0 <= v["p99_ms"] + 0 && v["p99_ms"] + 0 <= v["max_ms"] + 0)) { print "FAIL: " phase ": p50 <= p99 <= max does not hold"; exit 1 }
      found = 1
    }
    END { if (!found) { print "FAIL: no result line for " phase; exit 1 } }' "$out" || exit 1
done
grep -Eq '^result ratio robots=3 p50=[0-9.]+ p99=[0-9.]+$' "$out" || { echo "FAIL: no ratio line"; exit 1; }
echo "PASS: loop ran; phases: $phases"
