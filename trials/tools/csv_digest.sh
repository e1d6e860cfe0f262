#!/usr/bin/env bash
# csv_digest.sh [--files] DIR: the digest of a study's trial CSVs (DIR/trials/*.csv, as
# `usar_trials --out DIR` writes them), for checking that a change left the trials byte-identical.
#
# Each CSV's sha256 is taken with its header's ` wall_s=<seconds>` field removed (wall time, the
# one field that differs between two runs of the same lockstep trials); the digest is the sha256
# of the list of those hashes, one `<sha256>  <file name>` line a file, in the shell's sorted
# order. This is the algorithm of the digests published in docs/ (e.g. 3f83a149...e211 in
# docs/performance.md): the same CSVs give the same digest.
#
# Prints `N files, all: <digest>`; with --files, each file's line first. Writes nothing.
# Exit 0; 1 if DIR has no trial CSVs; 2 for a bad command line.
set -euo pipefail
usage() { echo "usage: csv_digest.sh [--files] DIR   (DIR: a usar_trials --out folder)" >&2; exit 2; }
files=0
[ "${1:-}" = "--files" ] && { files=1; shift; }
[ $# -eq 1 ] || usage
dir="$1/trials"
[ -d "$dir" ] || { echo "csv_digest.sh: $dir: no such folder (DIR must be a usar_trials --out folder)" >&2; exit 1; }
cd "$dir"
shopt -s nullglob
csvs=(*.csv)
[ ${#csvs[@]} -gt 0 ] || { echo "csv_digest.sh: $dir has no .csv files" >&2; exit 1; }
list="$(for f in "${csvs[@]}"; do
  printf '%s  %s\n' "$(sed -E 's/ wall_s=[0-9.]+//' "$f" | sha256sum | cut -d' ' -f1)" "$f"
done)"
[ "$files" -eq 1 ] && printf '%s\n' "$list"
echo "${#csvs[@]} files, all: $(printf '%s\n' "$list" | sha256sum | cut -d' ' -f1)"
