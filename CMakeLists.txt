cmake_minimum_required(VERSION 3.25)
project(asmesh VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Adaptive meshes on evolving surfaces and boundary-integral drops")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASMESH_BUILD_TESTS "Build the tests" ON)
option(ASMESH_BUILD_BENCH "Build the benchmarks" ON)
option(ASMESH_WERROR "Treat warnings as errors" ON)
set(ASMESH_MARCH "native" CACHE STRING "-march for the library (empty: compiler default), e.g. x86-64-v3 for portable packages")
set(ASMESH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(draco REQUIRED)
find_package(nanoflann QUIET)

# Warnings and sanitizers for everything built here.
set(ASMESH_WARNINGS -Wall -Wextra)
if(ASMESH_WERROR)
  list(APPEND ASMESH_WARNINGS -Werror)
endif()
add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:${ASMESH_WARNINGS}>")
if(ASMESH_SANITIZE)
  add_compile_options(-fsanitize=${ASMESH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ASMESH_SANITIZE})
  # GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 code in
  # instrumented builds; the warning stays on in normal builds.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  endif()
endif()

# libFuzzer harnesses (tests/fuzz, tools/run-fuzz.sh): everything is built
# with coverage instrumentation for libFuzzer plus ASan and UBSan; the
# harnesses link libFuzzer's main. clang only.
option(ASMESH_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
if(ASMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ASMESH_FUZZ=ON needs clang (CC=clang CXX=clang++)")
  endif()
  if(ASMESH_SANITIZE)
    message(FATAL_ERROR "ASMESH_FUZZ=ON brings its own sanitizers; leave ASMESH_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  # Instrumented loops cannot always be vectorized: clang then warns about
  # every "#pragma omp simd" it could not honour.
  add_compile_options(-Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(include/asmesh/asmesh_version.h.in
               ${PROJECT_BINARY_DIR}/include/asmesh/asmesh_version.h @ONLY)

# ---------------------------------------------------------------- library ---
# One object library compiled once with hidden visibility; the shared library
# exports only the C API, and a static archive of the same objects lets the
# C++ unit tests reach the internals.
file(GLOB ASMESH_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/geometry/*.cpp src/remesh/*.cpp src/evolve/*.cpp
     src/bem/*.cpp src/io/*.cpp src/capi/*.cpp)
add_library(asmesh_objects OBJECT ${ASMESH_SOURCES})
if(ASMESH_FUZZ)
  # Only the parsers (src/io) get libFuzzer's comparison tracing, where it
  # pays; elsewhere it made a restructuring ~100x slower (Eigen's small
  # inline functions, out of line under instrumentation, compare in every
  # call). Edge counters stay everywhere.
  foreach(src ${ASMESH_SOURCES})
    if(NOT src MATCHES "/src/io/")
      set_property(SOURCE ${src} APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
    endif()
  endforeach()
endif()
target_include_directories(asmesh_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_compile_definitions(asmesh_objects PRIVATE ASMESH_BUILDING_LIBRARY)
target_link_libraries(asmesh_objects PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_include_directories(asmesh_objects SYSTEM PUBLIC $<TARGET_PROPERTY:draco::draco_static,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(asmesh_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(asmesh_objects PRIVATE -O3)
if(ASMESH_MARCH)
  target_compile_options(asmesh_objects PRIVATE -march=${ASMESH_MARCH})
endif()

add_library(asmesh SHARED $<TARGET_OBJECTS:asmesh_objects>)
add_library(asmesh::asmesh ALIAS asmesh)
target_include_directories(asmesh PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(asmesh PRIVATE draco::draco_static OpenMP::OpenMP_CXX)
target_link_options(asmesh PRIVATE
  "LINKER:--version-script=${PROJECT_SOURCE_DIR}/src/capi/asmesh.map"
  "LINKER:--exclude-libs,ALL" "LINKER:--as-needed")
if(NOT ASMESH_FUZZ)
  # (clang's sanitizer runtimes live in the executable, so a fuzz build's
  # library has undefined __asan_/__ubsan_ symbols until it is loaded.)
  target_link_options(asmesh PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(asmesh PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/capi/asmesh.map
  EXPORT_NAME asmesh)

# Internal static archive for the C++ unit tests only (not installed).
add_library(asmesh_internal STATIC $<TARGET_OBJECTS:asmesh_objects>)
target_link_libraries(asmesh_internal PUBLIC asmesh_objects draco::draco_static)

# --------------------------------------------------------------------- CLI ---
add_subdirectory(tools/asmesh)
add_subdirectory(tools/diag)

# ----------------------------------------------------------------- install ---
include(CMakePackageConfigHelpers)
install(TARGETS asmesh EXPORT asmeshTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/asmesh/asmesh.h ${PROJECT_BINARY_DIR}/include/asmesh/asmesh_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/asmesh)
install(EXPORT asmeshTargets NAMESPACE asmesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asmesh)
configure_package_config_file(cmake/asmeshConfig.cmake.in
  ${PROJECT_BINARY_DIR}/asmeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asmesh)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/asmeshConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/asmeshConfig.cmake ${PROJECT_BINARY_DIR}/asmeshConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asmesh)
# The .pc file is relocatable: prefix relative to its own directory.
file(RELATIVE_PATH ASMESH_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" ASMESH_PC_TO_PREFIX "${ASMESH_PC_TO_PREFIX}")
configure_file(cmake/asmesh.pc.in ${PROJECT_BINARY_DIR}/asmesh.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/asmesh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ------------------------------------------------------------ tests, bench ---
if(ASMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bindings/julia)
endif()
# ---------------------------------------------------------------- bindings ---
option(ASMESH_BUILD_FORTRAN "Build the Fortran module (if a Fortran compiler is found)" ON)
if(ASMESH_BUILD_FORTRAN)
  add_subdirectory(bindings/fortran)   # library always; fortran.* tests only with ASMESH_BUILD_TESTS
endif()
if(ASMESH_BUILD_TESTS)
  add_subdirectory(bindings/rust)      # rust.cargo_test (skipped, with the reason, without cargo)
endif()
if(ASMESH_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(ASMESH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
