# soak.short: the first stretch of the soak runs of docs/reliability.md
# (tests/soak/soak.hpp, long runs: bench/soak_restructure.cpp and `asmesh
# simulate`), failing if mesh quality or volume leave the bounds taken from
# the 10,000-step runs. Public C API only, linked against the shared library.
add_executable(soak_short_test soak_short_test.cpp)
target_link_libraries(soak_short_test PRIVATE asmesh)
add_test(NAME soak.short COMMAND soak_short_test)
set_tests_properties(soak.short PROPERTIES TIMEOUT 600 LABELS soak)
