# libFuzzer targets (clang only): cmake -DCOOPDYNA_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ ...
# Seed corpora are in corpus/<target>/. scripts/fuzz.sh runs them.
function(coopdyna_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

coopdyna_fuzzer(fuzz_maze_parser FuzzMazeParser.cpp coopdyna_engine)
coopdyna_fuzzer(fuzz_checkpoint FuzzCheckpoint.cpp coopdyna_engine)
