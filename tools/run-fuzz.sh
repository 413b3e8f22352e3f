#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang, ASan + UBSan) in their
# own build directory and runs each for a bounded time on a copy of its seed
# corpus. Fails if any harness finds a crash, leak, UB, timeout or
# out-of-memory; the input is kept under BUILD/fuzz-artifacts/HARNESS/.
#
#   tools/run-fuzz.sh [SECONDS] [HARNESS ...]
#
# SECONDS per harness (default 30: the seven harnesses take ~4 minutes in
# CI). HARNESS names (fuzz_read_obj, fuzz_decode, ...) limit the run.
# Before fuzzing, every file of tests/data/fuzz-regressions/HARNESS/ (inputs
# that once failed) is run through its harness. Environment:
# ASMESH_FUZZ_BUILD_DIR (default build-fuzz), ASMESH_FUZZ_JOBS (build jobs),
# ASMESH_FUZZ_NO_BUILD=1 (run the harnesses as built, without rebuilding).
# A summary line per harness gives the executions, coverage (libFuzzer's
# "cov" edges and "ft" features) and the corpus size reached.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_FUZZ_BUILD_DIR:-$here/build-fuzz}"
seconds="${1:-30}"
shift || true
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: tools/run-fuzz.sh [SECONDS] [HARNESS ...]" >&2
  exit 2
fi
all=(fuzz_read_obj fuzz_read_off fuzz_read_ply fuzz_ply_binary fuzz_read_draco fuzz_decode
     fuzz_restructure)
if [ $# -gt 0 ]; then harnesses=("$@"); else harnesses=("${all[@]}"); fi

if [ -z "${ASMESH_FUZZ_NO_BUILD:-}" ]; then
  "$here/tools/deps.sh"
  CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DASMESH_FUZZ=ON -DASMESH_BUILD_TESTS=OFF -DASMESH_BUILD_BENCH=OFF \
    -DASMESH_BUILD_FORTRAN=OFF >/dev/null
  cmake --build "$build" -j"${ASMESH_FUZZ_JOBS:-$(nproc)}" --target "${harnesses[@]}"
fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_NUM_THREADS=1

dict_of() {
  case "$1" in
    fuzz_read_obj) echo "$here/tests/fuzz/dict/obj.dict" ;;
    fuzz_read_off) echo "$here/tests/fuzz/dict/off.dict" ;;
    fuzz_read_ply) echo "$here/tests/fuzz/dict/ply.dict" ;;
    *) echo "" ;;
  esac
}
max_len_of() {
  case "$1" in
    fuzz_restructure) echo 512 ;;
    *) echo 8192 ;;
  esac
}

failed=()
summary=()
for h in "${harnesses[@]}"; do
  exe="$build/tests/fuzz/$h"
  seeds="$here/tests/fuzz/corpus/$h"
  [ -x "$exe" ] || { echo "run-fuzz: no harness $exe" >&2; exit 2; }
  [ -d "$seeds" ] || { echo "run-fuzz: no seed corpus $seeds" >&2; exit 2; }
  artifacts="$build/fuzz-artifacts/$h"
  work="$build/fuzz-corpus/$h"
  log="$build/fuzz-logs/$h.log"
  rm -rf "$work"
  mkdir -p "$artifacts" "$work" "$(dirname "$log")"
  cp "$seeds"/* "$work"/
  # Inputs that once failed must pass (clean error or valid mesh).
  regressions="$here/tests/data/fuzz-regressions/$h"
  if [ -d "$regressions" ] && compgen -G "$regressions/*" >/dev/null; then
    if ! "$exe" -runs=1 "$regressions"/* >"$log.regressions" 2>&1; then
      echo "run-fuzz: $h fails on a regression input (log: $log.regressions)" >&2
      tail -n 30 "$log.regressions" >&2
      failed+=("$h (regression)")
      continue
    fi
  fi
  args=(-max_total_time="$seconds" -timeout=25 -rss_limit_mb=2560 -malloc_limit_mb=1024
        -max_len="$(max_len_of "$h")" -print_final_stats=1 -artifact_prefix="$artifacts/")
  dict="$(dict_of "$h")"
  [ -n "$dict" ] && args+=(-dict="$dict")
  # Restructuring runs are slow (a few per second): let inputs reach their
  # full length at once instead of growing it with the run count.
  [ "$h" = fuzz_restructure ] && args+=(-len_control=0)
  echo "run-fuzz: $h for ${seconds} s"
  status=0
  "$exe" "${args[@]}" "$work" >"$log" 2>&1 || status=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
  last="$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<<"$last")"
  summary+=("$(printf '%-18s %10s runs  cov %6s  ft %6s  corpus %s' "$h" "${runs:-?}" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}")")
  if [ "$status" -ne 0 ]; then
    echo "run-fuzz: $h FAILED (exit $status); log $log; input(s) in $artifacts:" >&2
    ls -1 "$artifacts" >&2 || true
    grep -E "ERROR|SUMMARY|oracle failed|runtime error" "$log" | head -n 20 >&2 || true
    failed+=("$h")
  fi
done

echo "run-fuzz: ${seconds} s per harness"
for line in "${summary[@]}"; do echo "  $line"; done
if [ ${#failed[@]} -ne 0 ]; then
  echo "run-fuzz: failures: ${failed[*]}" >&2
  echo "run-fuzz: reproduce with $build/tests/fuzz/HARNESS INPUT" >&2
  exit 1
fi
