#!/usr/bin/env bash
# Valgrind memcheck of every C API test (tests/capi, issue #6): builds only
# the library and the C API tests in build-vg/ (RelWithDebInfo, without
# -march=native: valgrind does not know AVX-512), then runs each test
# binary under memcheck and fails on any memcheck error (invalid read or
# write, use of uninitialised values, bad free, ...) or any definitely or
# indirectly lost block. Logs: build-vg/valgrind/<test>.log.
#
# Usage: tools/run-valgrind-tests.sh [TEST ...]   (names as in tests/capi:
#        mesh, io, threads, ...; default all)
# ASMESH_VG_BUILD_DIR overrides build-vg; ASMESH_VG_NO_BUILD=1 reuses it;
# ASMESH_VG_JOBS tests run at a time (default: the number of cores).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_VG_BUILD_DIR:-$here/build-vg}"
"$here/tools/deps.sh"
command -v valgrind >/dev/null || { echo "run-valgrind-tests: valgrind is not installed" >&2; exit 1; }

if [ $# -gt 0 ]; then
  names=("$@")
else
  names=()
  for src in "$here"/tests/capi/*_test.c; do
    n="$(basename "$src" .c)"
    names+=("${n%_test}")
  done
fi
targets=()
for n in "${names[@]}"; do targets+=("capi_${n}_test"); done

if [ "${ASMESH_VG_NO_BUILD:-0}" != 1 ]; then
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DASMESH_MARCH= \
        -DASMESH_BUILD_BENCH=OFF -DASMESH_BUILD_FORTRAN=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
fi

logs="$build/valgrind"
mkdir -p "$logs"
# Two OpenMP threads, so that the code of the workers runs under memcheck
# too (the vertex fits always run as a team; the boundary-integral sums go
# parallel from 448 nodes); passive waiting, since valgrind runs one thread
# at a time and a spinning worker would only burn its time slices. libgomp
# keeps its thread pool and thread-local data to process exit: those blocks
# are "still reachable" or "possibly lost", not counted as errors.
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
# Runs one test under memcheck; writes its result line to $logs/<test>.result.
run_one() {
  local n="$1" exe="$build/tests/capi/capi_${1}_test" log="$logs/capi_${1}_test.log"
  local t0 t1 rc=0 summary
  t0=$(date +%s)
  # --error-exitcode: any memcheck error, and with --errors-for-leak-kinds
  # any definite or indirect leak, makes the run fail (a failing test fails
  # it too, with the test's own exit status).
  (cd "$build/tests/capi" && valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
      --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
      --track-origins=yes --child-silent-after-fork=yes --log-file="$log" "$exe" \
      >"$log.out" 2>&1) || rc=$?
  t1=$(date +%s)
  summary="$(grep -E 'ERROR SUMMARY' "$log" | tail -1 | sed 's/^==[0-9]*== //')"
  printf '%-24s %4ds  exit %-3s %s\n' "capi_${n}_test" $((t1 - t0)) "$rc" "$summary" \
    >"$logs/capi_${n}_test.result"
  return 0
}

# The tests run side by side, ASMESH_VG_JOBS at a time (default: the cores;
# memcheck runs each program on one core).
jobs_max="${ASMESH_VG_JOBS:-$(nproc)}"
start=$(date +%s)
rm -f "$logs"/*.result
# The slowest first (memcheck times on 2 cores: threads ~3, restructure ~2,
# step ~1 minutes; the others a few seconds each).
order=()
for slow in threads restructure step; do
  for n in "${names[@]}"; do [ "$n" = "$slow" ] && order+=("$n"); done
done
for n in "${names[@]}"; do
  case "$n" in threads | restructure | step) ;; *) order+=("$n") ;; esac
done
running=0
for n in "${order[@]}"; do
  if [ "$running" -ge "$jobs_max" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$n" &
  running=$((running + 1))
done
wait
failed=()
for n in "${names[@]}"; do
  result="$logs/capi_${n}_test.result"
  cat "$result"
  if ! grep -q 'exit 0 ' "$result"; then
    failed+=("capi_${n}_test")
    log="$logs/capi_${n}_test.log"
    echo "---- $log" >&2
    grep -E '^==[0-9]+== (Invalid|Conditional|Use of|Mismatched|Syscall|.*definitely|.*indirectly|   (at|by) )' "$log" | head -60 >&2 || true
    tail -20 "$log.out" >&2 || true
  fi
done
echo "run-valgrind-tests: ${#names[@]} tests in $(( $(date +%s) - start )) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "run-valgrind-tests: FAILED: ${failed[*]} (logs in $logs)" >&2
  exit 1
fi
echo "run-valgrind-tests: clean (no memcheck errors, no definite or indirect leaks)"
