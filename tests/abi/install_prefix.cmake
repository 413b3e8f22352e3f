# abi.install (fixture of the downstream tests): installs the build tree into
# STAGE, then moves it to PREFIX, so that the downstream tests also prove that
# the install tree is relocatable, and checks that it holds what a user needs.
#   cmake -DBUILD=<build dir> -DSTAGE=<dir> -DPREFIX=<dir> -DLIBDIR=lib
#         -DINCLUDEDIR=include -DSONAME=libasmesh.so.0 -P install_prefix.cmake
foreach(v BUILD STAGE PREFIX LIBDIR INCLUDEDIR SONAME)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_prefix.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${STAGE} ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${STAGE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed:\n${out}\n${err}")
endif()
file(RENAME ${STAGE} ${PREFIX})

set(required
  ${INCLUDEDIR}/asmesh/asmesh.h
  ${INCLUDEDIR}/asmesh/asmesh_version.h
  ${LIBDIR}/libasmesh.so          # the link-time name (-lasmesh)
  ${LIBDIR}/${SONAME}             # the run-time name
  ${LIBDIR}/cmake/asmesh/asmeshConfig.cmake
  ${LIBDIR}/cmake/asmesh/asmeshConfigVersion.cmake
  ${LIBDIR}/cmake/asmesh/asmeshTargets.cmake
  ${LIBDIR}/pkgconfig/asmesh.pc)
set(missing "")
foreach(f IN LISTS required)
  if(NOT EXISTS ${PREFIX}/${f})
    list(APPEND missing ${f})
  endif()
endforeach()
if(missing)
  string(REPLACE ";" "\n  " missing "${missing}")
  message(FATAL_ERROR "the install tree lacks:\n  ${missing}")
endif()
# Nothing installed may refer to the build tree or the staging directory.
file(GLOB_RECURSE texts ${PREFIX}/${LIBDIR}/cmake/*.cmake ${PREFIX}/${LIBDIR}/pkgconfig/*.pc)
foreach(f IN LISTS texts)
  file(READ ${f} content)
  foreach(dir ${BUILD} ${STAGE})
    string(FIND "${content}" "${dir}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} refers to ${dir}")
    endif()
  endforeach()
endforeach()
file(GLOB_RECURSE installed RELATIVE ${PREFIX} ${PREFIX}/*)
list(SORT installed)
string(REPLACE ";" "\n  " listing "${installed}")
message(STATUS "installed into ${PREFIX}:\n  ${listing}")
