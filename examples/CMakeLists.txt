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

# The paper's mesh examples (Sec. 3 and the gap scale of Sec. 4.4), one
# program with subcommands; docs/remesher.md "Paper examples". The tests run
# the --quick versions, whose results the program checks against the
# paper's equations (exit status 3 on a failed check).
add_executable(example_paper paper.c)
target_link_libraries(example_paper PRIVATE asmesh m)
set_target_properties(example_paper PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_compile_options(example_paper PRIVATE -pedantic)
if(ASMESH_BUILD_TESTS)
  foreach(cmd sphere particle strain gap)
    add_test(NAME example.paper_${cmd}
             COMMAND example_paper ${cmd} --quick
                     --out ${CMAKE_CURRENT_BINARY_DIR}/tmp/paper_${cmd})
    set_tests_properties(example.paper_${cmd} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
                         TIMEOUT 120)
  endforeach()
endif()
