#!/usr/bin/env bash
# The threading test (c.threads: eight host threads restructuring and
# stepping their own meshes at once, plus per-thread last errors) built with
# ThreadSanitizer in its own build directory.
#
# OpenMP: Debian's libgomp is not built with TSan, so its internal
# synchronisation would be reported as races; OMP_NUM_THREADS=1 keeps the
# OpenMP regions on the calling thread. What is checked is the library's own
# promise: distinct handles on distinct host threads share no unsynchronised
# state (log sink, last error, parameter tables, statics).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_TSAN_BUILD_DIR:-$here/build-tsan}"
"$here/tools/deps.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DASMESH_SANITIZE=thread -DASMESH_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target capi_threads_test capi_errors_test
export OMP_NUM_THREADS=1
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
ctest --test-dir "$build" --output-on-failure --timeout 900 -R '^c\.(threads|errors)$'
