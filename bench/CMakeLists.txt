# Benchmarks: one executable per bench/*.cpp (built with the library's own
# optimisation flags). They are run by hand or by tools/run-benchmarks, never
# as timed assertions in tests. remesh_cgal.cpp needs CGAL (libcgal-dev,
# header-only) and is built only where CGAL is found.
file(GLOB ASMESH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM ASMESH_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/remesh_cgal.cpp)
find_package(CGAL 5.5 QUIET)
if(CGAL_FOUND)
  list(APPEND ASMESH_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/remesh_cgal.cpp)
else()
  message(STATUS "CGAL not found: bench_remesh_cgal is not built (tools/deps.sh installs libcgal-dev)")
endif()
foreach(src ${ASMESH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE asmesh_internal)
  target_compile_options(bench_${name} PRIVATE -O3)
  if(ASMESH_MARCH)
    target_compile_options(bench_${name} PRIVATE -march=${ASMESH_MARCH})
  endif()
endforeach()
if(CGAL_FOUND)
  target_link_libraries(bench_remesh_cgal PRIVATE CGAL::CGAL)
endif()
