# fortran.readme_example: the first ```fortran block of README.md must be
# the text of EXAMPLE (which CTest builds and runs as fortran.example_hello)
# and, with EXAMPLE2, the second one the text of EXAMPLE2
# (fortran.example_drop), so the README shows programs that run as shown.
# Usage: cmake -DREADME=README.md -DEXAMPLE=examples/hello.f90
#              [-DEXAMPLE2=examples/drop.f90] -P this
cmake_minimum_required(VERSION 3.25)
file(READ "${README}" readme)
set(rest "${readme}")
set(ordinal first)
foreach(example ${EXAMPLE} ${EXAMPLE2})
  file(READ "${example}" text)
  string(FIND "${rest}" "```fortran\n" start)
  if(start EQUAL -1)
    message(FATAL_ERROR "${README} has no ${ordinal} ```fortran block")
  endif()
  math(EXPR start "${start} + 11")
  string(SUBSTRING "${rest}" ${start} -1 rest)
  string(FIND "${rest}" "```" stop)
  string(SUBSTRING "${rest}" 0 ${stop} block)
  if(NOT block STREQUAL text)
    message(FATAL_ERROR "the ${ordinal} ```fortran block of ${README} differs from ${example}; copy the file into the README")
  endif()
  string(SUBSTRING "${rest}" ${stop} -1 rest)
  message(STATUS "OK: the ${ordinal} README example is ${example}")
  set(ordinal second)
endforeach()
