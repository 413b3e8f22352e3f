#!/usr/bin/env bash
# Configures and builds asmesh into ${ASMESH_BUILD_DIR:-build} (Release).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_BUILD_DIR:-$here/build}"
"$here/tools/deps.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
