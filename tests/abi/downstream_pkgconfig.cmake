# abi.downstream_pkgconfig: builds tests/downstream/main.c with a plain
#   cc main.c $(pkg-config --cflags --libs asmesh)
# against the installed (and relocated) prefix, then runs it.
#   cmake -DPREFIX=<prefix> -DSOURCE=<tests/downstream> -DWORK=<dir>
#         -DC_COMPILER=cc -DPKG_CONFIG=pkg-config -DLIBDIR=lib -DVERSION=x.y.z
#         -P downstream_pkgconfig.cmake
foreach(v PREFIX SOURCE WORK C_COMPILER PKG_CONFIG LIBDIR VERSION)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "downstream_pkgconfig.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ENV{PKG_CONFIG_PATH} ${PREFIX}/${LIBDIR}/pkgconfig)
unset(ENV{LD_LIBRARY_PATH})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("pkg-config --modversion" ${PKG_CONFIG} --modversion asmesh)
if(NOT last_output STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config reports asmesh ${last_output}, expected ${VERSION}")
endif()
# The .pc file is relocatable (${pcfiledir}): its directories must resolve
# into the prefix it was moved to, and hold the header and the library.
run("pkg-config --variable=includedir" ${PKG_CONFIG} --variable=includedir asmesh)
get_filename_component(includedir "${last_output}" REALPATH)
run("pkg-config --variable=libdir" ${PKG_CONFIG} --variable=libdir asmesh)
get_filename_component(libdir "${last_output}" REALPATH)
get_filename_component(real_prefix "${PREFIX}" REALPATH)
if(NOT EXISTS ${includedir}/asmesh/asmesh.h)
  message(FATAL_ERROR "asmesh.pc: includedir '${includedir}' has no asmesh/asmesh.h")
endif()
if(NOT EXISTS ${libdir}/libasmesh.so)
  message(FATAL_ERROR "asmesh.pc: libdir '${libdir}' has no libasmesh.so")
endif()
string(FIND "${libdir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "asmesh.pc: libdir '${libdir}' is outside the prefix ${real_prefix}")
endif()

run("pkg-config --cflags --libs" ${PKG_CONFIG} --cflags --libs asmesh)
separate_arguments(flags UNIX_COMMAND "${last_output}")
message(STATUS "pkg-config --cflags --libs asmesh: ${last_output}")
run("cc" ${C_COMPILER} -std=c99 -Wall -Wextra -pedantic -Werror ${SOURCE}/main.c ${flags}
    -Wl,-rpath,${libdir} -o ${WORK}/app)
run("app" ${WORK}/app)
message(STATUS "${last_output}")
