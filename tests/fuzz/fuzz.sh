#!/usr/bin/env bash
# The libFuzzer build and runs (docs/reliability.md, "Fuzzing").
#
#   fuzz.sh build [--build-dir D]                       configure (clang, USAR_FUZZ=ON) and build the targets
#   fuzz.sh run [--seconds S] [--seed N] [--build-dir D] [--no-build] [TARGET...]
#                                                       run each target S seconds (default 180), one at a time;
#                                                       --seed N makes the run repeatable (ctest uses it),
#                                                       default a new seed each run (exploration)
#   fuzz.sh list                                        the targets
#
# A run starts from the committed seeds (tests/fuzz/corpus/<target>/) and the inputs
# earlier runs found (D/corpus/<target>/, where new ones are added); crashes are written
# to D/crashes/<target>/ and fail the run. Runs are niced (USAR_FUZZ_NICE, default 15).
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
TARGETS=(profile_yaml behaviour_yaml world_yaml operator_json foxglove_frames operator_cdr)
BUILD="${USAR_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_EACH=180
SEED=0
DO_BUILD=1
JOBS="${USAR_JOBS:-2}"
NICE="${USAR_FUZZ_NICE:-15}"

log() { printf '\033[1m[fuzz]\033[0m %s\n' "$*" >&2; }
die() { printf '\033[1;31m[fuzz] error:\033[0m %s\n' "$*" >&2; exit 1; }

build() {
  local cxx="${USAR_FUZZ_CXX:-clang++-14}" cc="${USAR_FUZZ_CC:-clang-14}"
  command -v "$cxx" >/dev/null 2>&1 || die "$cxx not found (Debian package clang-14, see deps/debian-packages.txt)"
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    local launcher=()
    command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    log "configuring $BUILD ($cxx, USAR_FUZZ=ON)"
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
          -DUSAR_FUZZ=ON -DBUILD_TESTING=OFF -DUSAR_WERROR=OFF "${launcher[@]}" >/dev/null
  fi
  log "building the fuzz targets in $BUILD ($JOBS jobs)"
  cmake --build "$BUILD" --parallel "$JOBS" --target usar_fuzz_all >&2
}

run_one() {
  local t="$1" bin="$BUILD/fuzz/fuzz_$1"
  [ -x "$bin" ] || die "$bin is not built (fuzz.sh build)"
  local seeds="$HERE/corpus/$t" work="$BUILD/corpus/$t" crashes="$BUILD/crashes/$t"
  mkdir -p "$work" "$crashes"
  local args=(-max_total_time="$SECONDS_EACH" -max_len=8192 -timeout=10 -rss_limit_mb=2048
              -artifact_prefix="$crashes/" -print_final_stats=1)
  [ -f "$HERE/dict/$t.dict" ] && args+=(-dict="$HERE/dict/$t.dict")
  # A fixed seed replays the same sequence of mutations (the targets are deterministic), so a
  # time-limited run explores a prefix of one sequence: a CI run never meets an input that the
  # same seed's longer run here did not. Seed 0 lets libFuzzer pick one (printed in the log).
  [ "$SEED" -ne 0 ] && args+=(-seed="$SEED")
  log "$t: ${SECONDS_EACH} s, seed ${SEED/#0/random} (seeds $seeds, corpus $work)"
  local out="$BUILD/fuzz-$t.log" rc=0
  # shellcheck disable=SC2086
  nice -n "$NICE" "$bin" "${args[@]}" "$work" "$seeds" >"$out" 2>&1 || rc=$?
  # Summary: the last status line (execs/s, cov, corpus) and the final stats.
  local last; last="$(grep -E '^#[0-9]+' "$out" | tail -1 || true)"
  local execs; execs="$(grep -E 'stat::number_of_executed_units' "$out" | awk '{print $2}' || true)"
  local rate; rate="$(grep -E 'stat::average_exec_per_sec' "$out" | awk '{print $2}' || true)"
  printf '%-16s execs %-9s execs/s %-7s %s\n' "$t" "${execs:-?}" "${rate:-?}" "${last#*	}"
  if [ "$rc" -ne 0 ]; then
    tail -n 60 "$out" >&2
    die "$t failed (exit $rc): inputs in $crashes, log $out"
  fi
}

main() {
  local cmd="${1:-run}"; [ $# -gt 0 ] && shift
  local targets=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --seconds) SECONDS_EACH="$2"; shift 2 ;;
      --seed) SEED="$2"; shift 2
              [[ "$SEED" =~ ^[0-9]+$ ]] || die "--seed expects a non-negative integer, got '$SEED'" ;;
      --build-dir) BUILD="$2"; shift 2 ;;
      --no-build) DO_BUILD=0; shift ;;
      -*) die "unknown option $1" ;;
      *) targets+=("$1"); shift ;;
    esac
  done
  case "$cmd" in
    list) printf '%s\n' "${TARGETS[@]}" ;;
    build) build ;;
    run)
      [ "$DO_BUILD" -eq 1 ] && build
      [ ${#targets[@]} -gt 0 ] || targets=("${TARGETS[@]}")
      local t known
      for t in "${targets[@]}"; do
        known=0; for k in "${TARGETS[@]}"; do [ "$k" = "$t" ] && known=1; done
        [ "$known" -eq 1 ] || die "unknown target '$t' (targets: ${TARGETS[*]})"
      done
      for t in "${targets[@]}"; do run_one "$t"; done ;;
    *) die "usage: fuzz.sh build|run|list [--seconds S] [--seed N] [--build-dir D] [--no-build] [TARGET...]" ;;
  esac
}

main "$@"
