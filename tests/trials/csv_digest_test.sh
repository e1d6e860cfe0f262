#!/usr/bin/env bash
# trials/tools/csv_digest.sh: the study digest of the docs (wall_s removed, sha256 per CSV, one
# sha256 over the list). Pinned to the algorithm's value for a fixed study; blind to wall time
# only: a changed sample or another header field changes it.
set -euo pipefail
tool="$1" out="$2"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out/trials"
printf '# trial=a wall_s=12.5 sim_s=180.0\nt,c\n0.0,0.1\n' > "$out/trials/a.csv"
printf '# trial=b wall_s=3.0 sim_s=90.0\nt,c\n0.0,0.2\n' > "$out/trials/b.csv"
pinned="2 files, all: 6b2d96377d9b43e982826b077a9b76d30e9f92c212d3c8b94e4d7f57b6a56cbc"
[ "$("$tool" "$out")" = "$pinned" ] || fail "digest $("$tool" "$out"), expected $pinned"
sed -i 's/wall_s=12.5/wall_s=99.0/' "$out/trials/a.csv"
[ "$("$tool" "$out")" = "$pinned" ] || fail "another wall time changed the digest"
sed -i 's/sim_s=180.0/sim_s=181.0/' "$out/trials/a.csv"
[ "$("$tool" "$out")" != "$pinned" ] || fail "another header field left the digest unchanged"
sed -i 's/sim_s=181.0/sim_s=180.0/; s/0.0,0.1/0.0,0.3/' "$out/trials/a.csv"
[ "$("$tool" "$out")" != "$pinned" ] || fail "another sample left the digest unchanged"
[ "$("$tool" --files "$out" | head -1 | cut -c67-)" = "a.csv" ] || fail "--files does not list a.csv first"
rm "$out"/trials/*.csv
if "$tool" "$out" 2> /dev/null; then fail "a folder without CSVs gave a digest"; fi
echo "csv_digest.sh: pinned digest, blind to wall_s only"
