# A tiny downstream project that uses an installed asmesh the way a user
# would (abi.downstream_cmake):
#   cmake -S tests/downstream -B build -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.16)
project(asmesh_downstream LANGUAGES C)

find_package(asmesh CONFIG REQUIRED)
if(NOT TARGET asmesh::asmesh)
  message(FATAL_ERROR "asmeshConfig.cmake did not define asmesh::asmesh")
endif()
message(STATUS "found asmesh ${asmesh_VERSION} in ${asmesh_DIR}")

add_executable(app main.c)
set_target_properties(app PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(app PRIVATE asmesh::asmesh)
