# ABI and packaging tests (CTest names abi.*):
#   abi.exports               only asm_* exported, exactly the header's API, SONAME
#   abi.header_c99            asmesh.h as strict C99 (also compiled in the build)
#   abi.header_cxx17          asmesh.h as strict C++17 (also compiled in the build)
#   abi.install               cmake --install into a prefix, then relocate it
#   abi.downstream_cmake      find_package(asmesh CONFIG) project, built and run
#   abi.downstream_pkgconfig  cc $(pkg-config --cflags --libs asmesh), built and run
#   abi.installed_cli         the installed CLI runs without LD_LIBRARY_PATH (if built)
set(ASMESH_ABI_SONAME libasmesh.so.${PROJECT_VERSION_MAJOR})
set(ASMESH_HEADER ${PROJECT_SOURCE_DIR}/include/asmesh/asmesh.h)

# ---- exports ---------------------------------------------------------------
find_program(ASMESH_NM NAMES ${CMAKE_NM} nm REQUIRED)
find_program(ASMESH_READELF NAMES ${CMAKE_READELF} readelf REQUIRED)
add_test(NAME abi.exports
         COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:asmesh> -DHEADER=${ASMESH_HEADER}
                 -DSONAME=${ASMESH_ABI_SONAME} -DNM=${ASMESH_NM} -DREADELF=${ASMESH_READELF}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.cmake)

# ---- the header in strict C99 and C++17 -------------------------------------
# Beyond the contract's -Wall -Wextra -pedantic -Werror, a few warnings users
# commonly turn on, so that including asmesh.h never breaks their build.
set(ASMESH_ABI_C_FLAGS -std=c99 -Wall -Wextra -pedantic -Werror
    -Wstrict-prototypes -Wold-style-definition -Wundef -Wshadow -Wredundant-decls
    -Wmissing-prototypes)
set(ASMESH_ABI_CXX_FLAGS -std=c++17 -Wall -Wextra -pedantic -Werror
    -Wold-style-cast -Wzero-as-null-pointer-constant -Wundef -Wshadow)
set(ASMESH_ABI_INCLUDES -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_BINARY_DIR}/include)

# Part of the build: a header that does not compile breaks `cmake --build`.
add_library(abi_header_c99 OBJECT header_c99.c)
set_target_properties(abi_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                C_EXTENSIONS OFF)
target_include_directories(abi_header_c99 PRIVATE
  $<TARGET_PROPERTY:asmesh,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(abi_header_c99 PRIVATE ${ASMESH_ABI_C_FLAGS})
add_library(abi_header_cxx17 OBJECT header_cxx17.cpp)
set_target_properties(abi_header_cxx17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                  CXX_EXTENSIONS OFF)
target_include_directories(abi_header_cxx17 PRIVATE
  $<TARGET_PROPERTY:asmesh,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(abi_header_cxx17 PRIVATE ${ASMESH_ABI_CXX_FLAGS})

# And as tests: run the compilers again with exactly these flags (nothing
# from CMake's own flags), with gcc/the configured compiler and with clang.
add_test(NAME abi.header_c99
         COMMAND ${CMAKE_C_COMPILER} ${ASMESH_ABI_C_FLAGS} ${ASMESH_ABI_INCLUDES}
                 -fsyntax-only ${CMAKE_CURRENT_SOURCE_DIR}/header_c99.c)
add_test(NAME abi.header_cxx17
         COMMAND ${CMAKE_CXX_COMPILER} ${ASMESH_ABI_CXX_FLAGS} ${ASMESH_ABI_INCLUDES}
                 -fsyntax-only ${CMAKE_CURRENT_SOURCE_DIR}/header_cxx17.cpp)
find_program(ASMESH_CLANG clang)
find_program(ASMESH_CLANGXX clang++)
if(ASMESH_CLANG AND NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  add_test(NAME abi.header_c99_clang
           COMMAND ${ASMESH_CLANG} ${ASMESH_ABI_C_FLAGS} ${ASMESH_ABI_INCLUDES}
                   -fsyntax-only ${CMAKE_CURRENT_SOURCE_DIR}/header_c99.c)
endif()
if(ASMESH_CLANGXX AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_test(NAME abi.header_cxx17_clang
           COMMAND ${ASMESH_CLANGXX} ${ASMESH_ABI_CXX_FLAGS} ${ASMESH_ABI_INCLUDES}
                   -fsyntax-only ${CMAKE_CURRENT_SOURCE_DIR}/header_cxx17.cpp)
endif()

# ---- install and downstream use ------------------------------------------------
set(ASMESH_ABI_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(ASMESH_ABI_PREFIX ${ASMESH_ABI_WORK}/prefix)
add_test(NAME abi.install
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
                 -DSTAGE=${ASMESH_ABI_WORK}/stage -DPREFIX=${ASMESH_ABI_PREFIX}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DSONAME=${ASMESH_ABI_SONAME}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.cmake)
set_tests_properties(abi.install PROPERTIES FIXTURES_SETUP asmesh_prefix TIMEOUT 300)

add_test(NAME abi.downstream_cmake
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${ASMESH_ABI_PREFIX}
                 -DSOURCE=${PROJECT_SOURCE_DIR}/tests/downstream
                 -DWORK=${ASMESH_ABI_WORK}/downstream_cmake -DC_COMPILER=${CMAKE_C_COMPILER}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DSONAME=${ASMESH_ABI_SONAME}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream_cmake.cmake)
find_program(ASMESH_PKG_CONFIG NAMES pkg-config pkgconf REQUIRED)
add_test(NAME abi.downstream_pkgconfig
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${ASMESH_ABI_PREFIX}
                 -DSOURCE=${PROJECT_SOURCE_DIR}/tests/downstream
                 -DWORK=${ASMESH_ABI_WORK}/downstream_pkgconfig
                 -DC_COMPILER=${CMAKE_C_COMPILER} -DPKG_CONFIG=${ASMESH_PKG_CONFIG}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DVERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream_pkgconfig.cmake)
set_tests_properties(abi.downstream_cmake abi.downstream_pkgconfig PROPERTIES
                     FIXTURES_REQUIRED asmesh_prefix TIMEOUT 300)

# The installed command-line tool must find the installed library by itself
# (an install RUNPATH such as $ORIGIN/../lib), without LD_LIBRARY_PATH.
if(TARGET asmesh_cli)
  add_test(NAME abi.installed_cli
           COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH
                   ${ASMESH_ABI_PREFIX}/${CMAKE_INSTALL_BINDIR}/asmesh --version)
  set_tests_properties(abi.installed_cli PROPERTIES FIXTURES_REQUIRED asmesh_prefix
                       PASS_REGULAR_EXPRESSION "asmesh ${PROJECT_VERSION}")
endif()
