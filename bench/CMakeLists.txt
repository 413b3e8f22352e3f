# Benchmarks: one executable per bench/*.cpp (built with the library's own
# optimisation flags). They are run by hand or by tools/run-benchmarks, never
# as timed assertions in tests.
file(GLOB ASMESH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${ASMESH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE asmesh_internal)
  target_compile_options(bench_${name} PRIVATE -O3)
  if(ASMESH_MARCH)
    target_compile_options(bench_${name} PRIVATE -march=${ASMESH_MARCH})
  endif()
endforeach()
