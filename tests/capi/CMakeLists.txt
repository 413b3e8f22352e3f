# C API tests (cmocka, C99): each tests/capi/<name>_test.c is one executable
# linked against the SHARED library (public API only) and registered in CTest
# as c.<name> (c.mesh_create, c.mesh, c.fields, c.params, c.errors, c.io).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
find_package(Threads REQUIRED)

set(ASMESH_CAPI_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${ASMESH_CAPI_TMP})

file(GLOB ASMESH_CAPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.c)
foreach(src ${ASMESH_CAPI_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_test$" "" name ${stem})
  set(exe capi_${name}_test)
  add_executable(${exe} ${src})
  set_target_properties(${exe} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                          C_EXTENSIONS OFF)
  target_compile_options(${exe} PRIVATE -pedantic)
  target_compile_definitions(${exe} PRIVATE ASMESH_CAPI_TMP="${ASMESH_CAPI_TMP}")
  target_link_libraries(${exe} PRIVATE asmesh PkgConfig::CMOCKA Threads::Threads m)
  add_test(NAME c.${name} COMMAND ${exe})
  set_tests_properties(c.${name} PROPERTIES TIMEOUT 120 LABELS capi)
endforeach()
