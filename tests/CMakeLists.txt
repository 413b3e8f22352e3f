# Test suites, all under CTest. Names begin with the language: cpp.* (GoogleTest
# on the internals), c.* (cmocka on the C API), abi.*, cli.*, ...
find_package(GTest REQUIRED)
include(GoogleTest)

set(ASMESH_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# C++ unit tests: one executable per tests/unit/*_test.cpp.
file(GLOB ASMESH_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
foreach(src ${ASMESH_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE asmesh_internal GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ASMESH_TEST_DATA="${ASMESH_TEST_DATA}"
                             ASMESH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(${name} TEST_PREFIX "cpp.${name}." DISCOVERY_TIMEOUT 60)
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capi/CMakeLists.txt)
  add_subdirectory(capi)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/abi/CMakeLists.txt)
  add_subdirectory(abi)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/soak/CMakeLists.txt)
  add_subdirectory(soak)
endif()
