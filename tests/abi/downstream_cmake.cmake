# abi.downstream_cmake: configures, builds and runs tests/downstream against
# the installed (and relocated) prefix with find_package(asmesh CONFIG).
#   cmake -DPREFIX=<prefix> -DSOURCE=<tests/downstream> -DWORK=<dir>
#         -DC_COMPILER=cc -DLIBDIR=lib -DSONAME=libasmesh.so.0 -P downstream_cmake.cmake
foreach(v PREFIX SOURCE WORK C_COMPILER LIBDIR SONAME)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "downstream_cmake.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
# Nothing from the environment may point cmake at the build tree.
unset(ENV{CMAKE_PREFIX_PATH})
unset(ENV{asmesh_DIR})
unset(ENV{LD_LIBRARY_PATH})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("configure" ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_C_COMPILER=${C_COMPILER}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
message(STATUS "${last_output}")
if(NOT last_output MATCHES "found asmesh [0-9.]+ in ${PREFIX}/")
  message(FATAL_ERROR "find_package(asmesh) did not find the installed package in ${PREFIX}")
endif()
run("build" ${CMAKE_COMMAND} --build ${WORK})
# CMake puts the imported library's directory into the build RPATH, so the
# app runs without LD_LIBRARY_PATH; check that it is the installed library.
run("ldd" ldd ${WORK}/app)
if(NOT last_output MATCHES "${SONAME} => ${PREFIX}/${LIBDIR}/${SONAME}")
  message(FATAL_ERROR "app does not load ${PREFIX}/${LIBDIR}/${SONAME}:\n${last_output}")
endif()
run("app" ${WORK}/app)
message(STATUS "${last_output}")
