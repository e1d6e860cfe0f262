#!/usr/bin/env bash
# ./usar faults [--kills N | --minutes M] [--lockstep] [--seed S] [--domain N] [--kill-sim] ...:
# the long fault-injection run (issue 21, item 5). The run and its checks are usar_faults
# (launcher/faults/usar_faults.cpp, checks in launcher/faults/core/); this only runs it niced.
# The short versions (three kills, real time and lockstep) run in ctest (launcher_faults_*_test).
set -euo pipefail
BUILD="${1:?build dir}"; shift 2  # the build and source dirs
exec nice -n 10 "$BUILD/bin/usar_faults" "$@"
