# fortran.readme_example: the first ```fortran block of README.md must be
# the text of EXAMPLE (which CTest builds and runs as fortran.example_hello),
# so the README shows a program that runs as shown.
# Usage: cmake -DREADME=README.md -DEXAMPLE=examples/hello.f90 -P this
cmake_minimum_required(VERSION 3.25)
file(READ "${README}" readme)
file(READ "${EXAMPLE}" example)
string(FIND "${readme}" "```fortran\n" start)
if(start EQUAL -1)
  message(FATAL_ERROR "${README} has no ```fortran block")
endif()
math(EXPR start "${start} + 11")
string(SUBSTRING "${readme}" ${start} -1 rest)
string(FIND "${rest}" "```" stop)
string(SUBSTRING "${rest}" 0 ${stop} block)
if(NOT block STREQUAL example)
  message(FATAL_ERROR "the first ```fortran block of ${README} differs from ${EXAMPLE}; copy the file into the README")
endif()
message(STATUS "OK: README example is ${EXAMPLE}")
