# Fortran binding: module `asmesh` (ISO_C_BINDING over the C API), built as
# the static library asmesh_fortran (alias asmesh::fortran), its tests
# (CTest names fortran.*) and examples. Needs a Fortran 2018 compiler
# (gfortran >= 12); without one nothing is built and the fortran.* tests are
# registered as skipped.
#
# Installed: lib/libasmesh_fortran.a, the compiled modules asmesh.mod,
# asmesh_c.mod and asmesh_handles.mod in lib/asmesh/fortran (.mod files are
# compiler-specific binaries, hence lib/ and not include/), and the CMake
# target asmesh::fortran in lib/cmake/asmesh/asmeshFortranTargets.cmake.

get_target_property(_asmesh_src asmesh SOURCE_DIR)
set(ASMESH_FORTRAN_HEADER ${_asmesh_src}/include/asmesh/asmesh.h)
file(GLOB ASMESH_FORTRAN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.f90)
set(ASMESH_FORTRAN_EXAMPLES hello drop legacy_cfd)

# These need no compiler: the raw interfaces, constants and structs must
# match the header, every wrapper must be called by a test, and the README
# examples must be the files that are built and run.
if(ASMESH_BUILD_TESTS)
  add_test(NAME fortran.header_sync
           COMMAND ${CMAKE_COMMAND} -DHEADER=${ASMESH_FORTRAN_HEADER}
                   -DRAW=${CMAKE_CURRENT_SOURCE_DIR}/asmesh_c.f90
                   -DWRAPPERS=${CMAKE_CURRENT_SOURCE_DIR}/asmesh.f90
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_header_sync.cmake)
  add_test(NAME fortran.wrapper_coverage
           COMMAND ${CMAKE_COMMAND} -DWRAPPERS=${CMAKE_CURRENT_SOURCE_DIR}/asmesh.f90
                   -DTESTS=${CMAKE_CURRENT_SOURCE_DIR}/tests
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_test_coverage.cmake)
  add_test(NAME fortran.readme_example
           COMMAND ${CMAKE_COMMAND} -DREADME=${CMAKE_CURRENT_SOURCE_DIR}/README.md
                   -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/examples/hello.f90
                   -DEXAMPLE2=${CMAKE_CURRENT_SOURCE_DIR}/examples/drop.f90
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_readme_example.cmake)
endif()

include(CheckLanguage)
check_language(Fortran)
if(NOT CMAKE_Fortran_COMPILER)
  message(STATUS "asmesh: no Fortran compiler found: the Fortran binding is not built, "
                 "its tests are reported as skipped (set CMAKE_Fortran_COMPILER or FC to enable it)")
  if(ASMESH_BUILD_TESTS)
    set(_names)
    foreach(src ${ASMESH_FORTRAN_TESTS})
      get_filename_component(name ${src} NAME_WE)
      if(name STREQUAL "error_stop")
        list(APPEND _names fortran.error_stop_mesh fortran.error_stop_param fortran.error_stop_series_copy)
      else()
        list(APPEND _names fortran.${name})
      endif()
    endforeach()
    foreach(name ${ASMESH_FORTRAN_EXAMPLES})
      list(APPEND _names fortran.example_${name})
    endforeach()
    foreach(t ${_names})
      add_test(NAME ${t} COMMAND ${CMAKE_COMMAND} -E echo
               "SKIPPED: no Fortran compiler was found when this build was configured")
      set_tests_properties(${t} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
    endforeach()
  endif()
  return()
endif()
enable_language(Fortran)

# Warnings. gfortran 12 compiles the module, tests and examples without a
# warning under -Wall -Wextra -std=f2018 -pedantic, so with ASMESH_WERROR
# they also get -Werror. The tests turn off two -Wextra warnings that are
# noise there: -Wcompare-reals (they compare doubles exactly on purpose) and
# -Wfunction-elimination (impure functions in logical expressions). -Werror
# is for gfortran only: other compilers' and versions' interop warnings
# differ, and they get their standard-conformance flags only.
set(ASMESH_Fortran_WARNINGS)
set(ASMESH_Fortran_WERROR)
if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
  set(ASMESH_Fortran_WARNINGS -Wall -Wextra -std=f2018 -pedantic)
  if(ASMESH_WERROR)
    set(ASMESH_Fortran_WERROR -Werror)
  endif()
elseif(CMAKE_Fortran_COMPILER_ID MATCHES "Intel")
  set(ASMESH_Fortran_WARNINGS -stand f18 -warn all)
endif()

add_library(asmesh_fortran STATIC asmesh_c.f90 asmesh.f90)
add_library(asmesh::fortran ALIAS asmesh_fortran)
set_target_properties(asmesh_fortran PROPERTIES
  Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mod
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME fortran)
target_compile_options(asmesh_fortran PRIVATE ${ASMESH_Fortran_WARNINGS} ${ASMESH_Fortran_WERROR})
target_include_directories(asmesh_fortran PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/mod>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_LIBDIR}/asmesh/fortran>)
target_link_libraries(asmesh_fortran PUBLIC asmesh)

install(TARGETS asmesh_fortran EXPORT asmeshFortranTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mod/asmesh.mod ${CMAKE_CURRENT_BINARY_DIR}/mod/asmesh_c.mod
              ${CMAKE_CURRENT_BINARY_DIR}/mod/asmesh_handles.mod
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/asmesh/fortran)
install(EXPORT asmeshFortranTargets NAMESPACE asmesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asmesh)

if(NOT ASMESH_BUILD_TESTS)
  return()
endif()

# Tests: one program per tests/*.f90, CTest name fortran.<file name>. Each
# exits with a non-zero code (error stop) on the first failed check. Files go
# to $ASMESH_TEST_TMP.
set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${_tmp})
set(_test_flags -g -fcheck=all -Wno-compare-reals -Wno-function-elimination)
if(NOT CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
  set(_test_flags -g)
endif()
include(CheckFortranSourceCompiles)
set(CMAKE_REQUIRED_FLAGS -fsanitize=address)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=address)
check_fortran_source_compiles("program p\nend program p" ASMESH_FORTRAN_HAVE_ASAN SRC_EXT f90)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
foreach(src ${ASMESH_FORTRAN_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(fortran_${name} ${src} tests/support/asmesh_test_support.f90 tests/support/reference.c)
  target_link_libraries(fortran_${name} PRIVATE asmesh_fortran)
  # (The flags are gfortran's: the C file of tests/support gets the
  # project's C warnings instead.)
  target_compile_options(fortran_${name} PRIVATE
    "$<$<COMPILE_LANGUAGE:Fortran>:${ASMESH_Fortran_WARNINGS};${ASMESH_Fortran_WERROR};${_test_flags}>")
  set_target_properties(fortran_${name} PROPERTIES
    Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mod_tests/${name})
  if(name STREQUAL "error_stop")
    # Failures without stat stop the program with the message.
    foreach(case mesh param series_copy)
      add_test(NAME fortran.error_stop_${case} COMMAND fortran_${name} ${case})
      set_tests_properties(fortran.error_stop_${case} PROPERTIES WORKING_DIRECTORY ${_tmp} TIMEOUT 60)
    endforeach()
    set_tests_properties(fortran.error_stop_mesh PROPERTIES
      PASS_REGULAR_EXPRESSION "asmesh: ASM_E_INVALID_MESH: asm_mesh_create: triangle 0 is degenerate")
    set_tests_properties(fortran.error_stop_param PROPERTIES
      PASS_REGULAR_EXPRESSION "asmesh: ASM_E_INVALID_ARGUMENT: asm_params_set_double: parameter 'epsilon'")
    set_tests_properties(fortran.error_stop_series_copy PROPERTIES
      PASS_REGULAR_EXPRESSION "asm_series_t cannot be copied")
    set_tests_properties(fortran.error_stop_mesh fortran.error_stop_param fortran.error_stop_series_copy
      PROPERTIES FAIL_REGULAR_EXPRESSION "NOT STOPPED")
    continue()
  endif()
  if(name STREQUAL "ownership" AND ASMESH_FORTRAN_HAVE_ASAN AND NOT ASMESH_SANITIZE)
    # Double frees, uses after free and leaked handles fail this test.
    target_compile_options(fortran_${name} PRIVATE -fsanitize=address -fno-omit-frame-pointer)
    target_link_options(fortran_${name} PRIVATE -fsanitize=address)
  endif()
  add_test(NAME fortran.${name} COMMAND fortran_${name})
  set_tests_properties(fortran.${name} PROPERTIES
    ENVIRONMENT "ASMESH_TEST_TMP=${_tmp}" TIMEOUT 120)
endforeach()

# Examples are built and run as tests too.
foreach(name ${ASMESH_FORTRAN_EXAMPLES})
  add_executable(fortran_example_${name} examples/${name}.f90)
  target_link_libraries(fortran_example_${name} PRIVATE asmesh_fortran)
  target_compile_options(fortran_example_${name} PRIVATE ${ASMESH_Fortran_WARNINGS} ${ASMESH_Fortran_WERROR})
  set_target_properties(fortran_example_${name} PROPERTIES
    Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mod_examples/${name})
  add_test(NAME fortran.example_${name} COMMAND fortran_example_${name})
  set_tests_properties(fortran.example_${name} PROPERTIES
    WORKING_DIRECTORY ${_tmp} TIMEOUT 120)
endforeach()
