#!/bin/sh
# CTest driver of the julia.* tests (see CMakeLists.txt beside this file).
# Usage: run-julia.sh JULIA PROJECT SCRIPT [ARGS...]
# Exits 77 (reported by CTest as skipped) if JULIA is missing or
# ASMESH_JULIA_SKIP_REASON is set.
julia="$1"
project="$2"
shift 2
if [ -n "${ASMESH_JULIA_SKIP_REASON:-}" ]; then
  echo "SKIPPED: $ASMESH_JULIA_SKIP_REASON"
  exit 77
fi
if [ ! -x "$julia" ]; then
  echo "SKIPPED: no Julia at $julia; run tools/julia-runtime.sh to unpack the Julia 1.5 runtime"
  exit 77
fi
exec "$julia" --startup-file=no --project="$project" "$@"
