#!/usr/bin/env bash
# ./usar trials --quick, checked: every trial ran, each CSV has its samples,
# the tables, plots and report exist and the report states the findings.
set -euo pipefail
runner="$1" out="$2" domains="$3"
rm -rf "$out"
"$runner" --quick --out "$out" --domains "$domains"
fail() { echo "FAIL: $*" >&2; exit 1; }
n=$(ls "$out"/trials/*.csv | wc -l)
[ "$n" -eq 3 ] || fail "expected 3 trial CSVs, found $n"
for f in "$out"/trials/*.csv; do
  grep -q 'failed=0' "$f" || fail "$f: trial failed: $(grep '^# failure' "$f" || true)"
  rows=$(grep -vc '^#' "$f")
  [ "$rows" -ge 3 ] || fail "$f: expected a header and at least 2 samples, found $rows lines"
done
# Teleoperation needs the operator; autonomy must not get any interaction.
grep -q 'operator_commands=0' "$out"/trials/*autonomous*.csv || fail "autonomous trial has operator commands"
tele=$(grep -o 'operator_commands=[0-9]*' "$out"/trials/*teleoperated*.csv | cut -d= -f2)
[ "$tele" -gt 0 ] || fail "the teleoperated trial got no operator commands"
for f in tables.md report.md plots/coverage_c10.svg plots/thesis_interactions_c10.svg; do
  [ -s "$out/$f" ] || fail "missing $f"
done
grep -q "## The thesis's findings" "$out/report.md" || fail "report has no findings section"
grep -q "blending needs fewer operator interactions than teleoperation | all worlds" "$out/report.md" \
  || fail "report does not check the interactions claim"
echo "quick study OK: $n trials"
