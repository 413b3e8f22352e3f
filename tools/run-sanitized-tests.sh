#!/usr/bin/env bash
# The whole test suite again, built with AddressSanitizer + UndefinedBehavior-
# Sanitizer (leak checking on) in its own build directory. The bindings that
# load the library into another runtime (Julia, Rust) report themselves as
# skipped there; the downstream-install tests run in the normal build only
# (an uninstrumented program cannot load an instrumented library).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_ASAN_BUILD_DIR:-$here/build-asan}"
"$here/tools/deps.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DASMESH_SANITIZE=address,undefined -DASMESH_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600 \
      -E '^abi\.downstream_'
