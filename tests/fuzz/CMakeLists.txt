# libFuzzer harnesses (ASMESH_FUZZ=ON, clang): one executable per entry
# point, each linked statically against the instrumented library objects and
# calling the public C API only. Run them with tools/run-fuzz.sh; seed
# corpora in corpus/<harness>/, dictionaries in dict/.
set(ASMESH_FUZZ_READERS obj OBJ off OFF ply PLY draco DRACO)
set(ASMESH_FUZZ_TARGETS)
while(ASMESH_FUZZ_READERS)
  list(POP_FRONT ASMESH_FUZZ_READERS name format)
  add_executable(fuzz_read_${name} fuzz_read.cpp)
  target_compile_definitions(fuzz_read_${name} PRIVATE FUZZ_FORMAT=ASM_FORMAT_${format})
  list(APPEND ASMESH_FUZZ_TARGETS fuzz_read_${name})
endwhile()
foreach(name ply_binary decode restructure)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  list(APPEND ASMESH_FUZZ_TARGETS fuzz_${name})
endforeach()
foreach(t ${ASMESH_FUZZ_TARGETS})
  target_link_libraries(${t} PRIVATE asmesh_internal)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz DEPENDS ${ASMESH_FUZZ_TARGETS})
