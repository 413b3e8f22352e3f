# Rust binding: the cargo workspace here (asmesh-sys, asmesh), tested by
# CTest as rust.cargo_test = `cargo test --offline` against the libasmesh of
# this build (ASMESH_LIB_DIR) with CARGO_TARGET_DIR inside the build tree.
# Without cargo, or in a sanitizer build (a non-instrumented Rust test
# binary cannot load an ASan-instrumented libasmesh), the test is reported
# as skipped with the reason, never as passed.
find_program(CARGO_EXECUTABLE cargo HINTS $ENV{CARGO_HOME}/bin $ENV{HOME}/.cargo/bin)

set(_skip "")
if(NOT CARGO_EXECUTABLE)
  set(_skip "cargo was not found when this build was configured (install Rust or set CARGO_EXECUTABLE)")
elseif(ASMESH_SANITIZE)
  set(_skip "ASMESH_SANITIZE=${ASMESH_SANITIZE}: Rust test binaries cannot load the instrumented libasmesh")
endif()

if(_skip)
  message(STATUS "asmesh: rust.cargo_test will be reported as skipped: ${_skip}")
  add_test(NAME rust.cargo_test COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${_skip}")
  set_tests_properties(rust.cargo_test PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  return()
endif()

get_target_property(_asmesh_src asmesh SOURCE_DIR)
add_test(NAME rust.cargo_test
  COMMAND ${CMAKE_COMMAND} -E env
    ASMESH_LIB_DIR=$<TARGET_FILE_DIR:asmesh>
    ASMESH_INCLUDE_DIR=${_asmesh_src}/include
    ASMESH_HEADER=${_asmesh_src}/include/asmesh/asmesh.h
    CARGO_TARGET_DIR=${CMAKE_CURRENT_BINARY_DIR}/cargo-target
    ${CARGO_EXECUTABLE} test --offline --manifest-path ${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(rust.cargo_test PROPERTIES TIMEOUT 900)
