# Examples: plain C99 programs on the public C API only (include/asmesh/asmesh.h).
foreach(name hello particle)
  add_executable(example_${name} ${name}.c)
  target_link_libraries(example_${name} PRIVATE asmesh m)
  set_target_properties(example_${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF)
  target_compile_options(example_${name} PRIVATE -pedantic)
endforeach()
# The README calls it `hello`.
set_target_properties(example_hello PROPERTIES OUTPUT_NAME hello)

if(ASMESH_BUILD_TESTS)
  # The README's example and the main example must keep working (tests/cli).
  set(_driver ${PROJECT_SOURCE_DIR}/tests/cli/cli_test.sh)
  add_test(NAME example.hello
           COMMAND bash ${_driver} example_hello $<TARGET_FILE:example_hello>)
  add_test(NAME example.particle
           COMMAND bash ${_driver} example_particle $<TARGET_FILE:example_particle>
                   $<TARGET_FILE:asmesh_cli>)
  set_tests_properties(example.hello example.particle PROPERTIES
                       ENVIRONMENT "ASMESH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()
if(ASMESH_BUILD_TESTS)
  add_test(NAME example.readme
           COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                   -DHELLO=${CMAKE_CURRENT_SOURCE_DIR}/hello.c
                   -P ${PROJECT_SOURCE_DIR}/tests/cli/readme_sync.cmake)
endif()
