#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every
# test suite under CTest (C++, C, ABI, CLI, bindings).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_BUILD_DIR:-$here/build}"
"$here/tools/build.sh"
"$here/tools/julia-runtime.sh"   # Julia 1.5 for the julia.* tests (Debian 11 packages, unpacked locally)
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600
