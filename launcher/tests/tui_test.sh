#!/usr/bin/env bash
# What a person sees when running usar_launch (issue 19, item 3), as a person would see it.
#   tui_test.sh BIN_DIR tty ROBOTS [--set k=v]...  the default profile in a detached tmux pane of 120x40:
#       waits for the live table, then checks from capture-pane that the frame fits the pane (the
#       header is not scrolled off, no line is wider than the pane), that every robot is accounted
#       for (a row each, or a "+N more" line), that no INFO service line is shown; then Ctrl-C
#       stops it cleanly.
#   tui_test.sh BIN_DIR log                        not a terminal: a 25-s run prints exactly 2 summary
#       lines (one per 10 s) and no status block.
# Needs USAR_DOMAIN (ctest's DDS label sets it); ports follow tests/support/process.cpp.
set -euo pipefail
bin=$(cd "$1" && pwd) mode=$2
shift 2
domain=${USAR_DOMAIN:?USAR_DOMAIN is not set}
ws=$((20000 + 2 * domain)) http=$((20000 + 2 * domain + 1))
work=$(mktemp -d)
sock="usar_tui_$$"
cleanup() {
  tmux -L "$sock" kill-server 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  [ -f "$work/pane.txt" ] && { echo "--- pane:" >&2; cat "$work/pane.txt" >&2; }
  exit 1
}
# Run in the temp dir: the services' files (run/alerts.journal, run/controllers/...) are relative.
out_dir=${USAR_BUILD_DIR:-$PWD}  # where the last pane is kept for a person to read
cd "$work"
common=(default --domain "$domain" --set "hmi.foxglove.port=$ws" --set "hmi.http.port=$http")

if [ "$mode" = log ]; then
  "$bin/usar_launch" "${common[@]}" --duration 25 >"$work/out.txt" 2>&1 </dev/null || fail "usar_launch exited $?: $(tail -5 "$work/out.txt")"
  n=$(grep -c '^summary     | ' "$work/out.txt" || true)
  [ "$n" = 2 ] || fail "expected 2 summary lines in 25 s (one per 10 s), got $n: $(grep '^summary' "$work/out.txt")"
  grep -q '^summary     | sim t=.* | 3 robots: ' "$work/out.txt" || fail "the summary line does not count 3 robots"
  if grep -q '^status      |' "$work/out.txt"; then fail "a status block was printed without --verbose"; fi
  grep -q 'all services stopped cleanly' "$work/out.txt" || fail "no clean stop"
  echo "log: $n summary lines in 25 s, no status block"
  echo "1 passed, 0 failed"
  exit 0
fi

[ "$mode" = tty ] || fail "mode must be tty or log, not '$mode'"
robots=$1
shift
width=120 height=40
cmd="TERM=xterm $(printf '%q ' "$bin/usar_launch" "${common[@]}" --set "world.robots=$robots" "$@"); echo \$? >$work/rc; sleep 600"
tmux -L "$sock" -f /dev/null new-session -d -c "$work" -s tui -x "$width" -y "$height" "$cmd"
# Wait for the table (the header and every robot heard from and online), not for a time.
deadline=$((SECONDS + 55))
while :; do
  tmux -L "$sock" capture-pane -p -t tui >"$work/pane.txt"
  if grep -q '^ROBOT ' "$work/pane.txt" && grep -q " |  $robots robots: " "$work/pane.txt" &&
     ! grep " |  $robots robots: " "$work/pane.txt" | grep -q 'no status yet\|offline\|service down'; then break; fi
  [ -f "$work/rc" ] && fail "usar_launch ended (exit $(cat "$work/rc")) before its table showed every robot"
  [ $SECONDS -lt $deadline ] || fail "no table with $robots robots online within 55 s"
  sleep 0.2
done
head -1 "$work/pane.txt" | grep -q '^USAR Teleautonomy: ' || fail "the title is not on the pane's first line (scrolled off)"
grep -qx "operator console: http://127.0.0.1:$http/" "$work/pane.txt" || fail "no console URL"
lines=$(wc -l <"$work/pane.txt")
[ "$lines" -le "$height" ] || fail "$lines lines in a $height-line pane"
wide=$(awk -v w="$width" 'length($0) > w' "$work/pane.txt" | wc -l)
[ "$wide" = 0 ] || fail "$wide lines wider than $width"
if grep -q '| INFO ' "$work/pane.txt"; then fail "INFO service lines on the terminal without --verbose"; fi
rows=$(grep -c '^robot_[0-9]* ' "$work/pane.txt" || true)
more=$(sed -n 's/^+\([0-9]*\) more: .*/\1/p' "$work/pane.txt")
[ $((rows + ${more:-0})) = "$robots" ] || fail "$rows robot rows + ${more:-0} more != $robots robots"
for i in $(seq 1 $((robots < 3 ? robots : 3))); do
  [ "$robots" -gt 30 ] || grep -q "^robot_$i " "$work/pane.txt" || fail "no row for robot_$i"
done
echo "tty $robots robots: $lines lines, $rows rows + ${more:-0} more, fits ${width}x${height}"
cp "$work/pane.txt" "$out_dir/tui_test_${robots}_robots.txt"
tmux -L "$sock" send-keys -t tui C-c
deadline=$((SECONDS + 40))
until [ -f "$work/rc" ]; do
  [ $SECONDS -lt $deadline ] || fail "usar_launch did not stop within 40 s of Ctrl-C"
  sleep 0.2
done
tmux -L "$sock" capture-pane -p -t tui >"$work/pane.txt"
[ "$(cat "$work/rc")" = 0 ] || fail "usar_launch exited $(cat "$work/rc") after Ctrl-C"
echo "1 passed, 0 failed"
