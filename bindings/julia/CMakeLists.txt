# Julia binding tests, under CTest as julia.*:
#   julia.runtests          bindings/julia/Asmesh/test/runtests.jl
#   julia.example_membrane  bindings/julia/Asmesh/examples/membrane.jl
# They run with the private Julia 1.5 runtime that tools/julia-runtime.sh
# unpacks (its wrapper bin/julia-asmesh), or with -DASMESH_JULIA=/path/to/julia.
# If that Julia is missing when the tests run, they are reported as SKIPPED
# (exit code 77 of run-julia.sh), never as passed.
if(NOT ASMESH_BUILD_TESTS)
  return()
endif()

# The prefix defaults as in tools/julia-runtime.sh: $ENV{ASMESH_JULIA_RUNTIME},
# else tools/julia-runtime/ in the source tree.
if(DEFINED ENV{ASMESH_JULIA_RUNTIME} AND NOT "$ENV{ASMESH_JULIA_RUNTIME}" STREQUAL "")
  set(_asmesh_julia_runtime_default "$ENV{ASMESH_JULIA_RUNTIME}")
else()
  set(_asmesh_julia_runtime_default "${PROJECT_SOURCE_DIR}/tools/julia-runtime")
endif()
set(ASMESH_JULIA_RUNTIME "${_asmesh_julia_runtime_default}"
    CACHE PATH "Prefix made by tools/julia-runtime.sh for the julia.* tests")
set(ASMESH_JULIA "" CACHE FILEPATH
    "Julia for the julia.* tests (default: ASMESH_JULIA_RUNTIME/bin/julia-asmesh)")
if(ASMESH_JULIA)
  set(_asmesh_julia "${ASMESH_JULIA}")
else()
  set(_asmesh_julia "${ASMESH_JULIA_RUNTIME}/bin/julia-asmesh")
endif()
if(NOT EXISTS "${_asmesh_julia}")
  message(STATUS "asmesh: no Julia at ${_asmesh_julia} (run tools/julia-runtime.sh): julia.* tests will be skipped")
endif()

# A sanitized libasmesh cannot be dlopen'ed into a Julia process that was not
# started with the sanitizer runtime: skip rather than fail.
set(_skip_reason "")
if(ASMESH_SANITIZE)
  set(_skip_reason "libasmesh is built with -fsanitize=${ASMESH_SANITIZE}, which Julia cannot load")
endif()

set(_pkg "${CMAKE_CURRENT_SOURCE_DIR}/Asmesh")
set(_run "${CMAKE_CURRENT_SOURCE_DIR}/run-julia.sh")

# Each test gets its own depot (package precompile cache) in the build tree,
# so that nothing is written to ~/.julia and parallel tests do not race.
add_test(NAME julia.runtests
         COMMAND sh "${_run}" "${_asmesh_julia}" "${_pkg}" "${_pkg}/test/runtests.jl")
add_test(NAME julia.example_membrane
         COMMAND sh "${_run}" "${_asmesh_julia}" "${_pkg}" "${_pkg}/examples/membrane.jl"
                 "${CMAKE_CURRENT_BINARY_DIR}/example_membrane")
foreach(_t runtests example_membrane)
  set_tests_properties(julia.${_t} PROPERTIES
    ENVIRONMENT "ASMESH_LIBRARY=$<TARGET_FILE:asmesh>;ASMESH_HEADER=${PROJECT_SOURCE_DIR}/include/asmesh/asmesh.h;JULIA_DEPOT_PATH=${CMAKE_CURRENT_BINARY_DIR}/depot-${_t};JULIA_PKG_OFFLINE=true;JULIA_NUM_THREADS=2;ASMESH_JULIA_SKIP_REASON=${_skip_reason}"
    SKIP_RETURN_CODE 77
    TIMEOUT 600
    LABELS "julia;bindings")
endforeach()
