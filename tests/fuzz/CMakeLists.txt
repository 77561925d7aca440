# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DBFSIM_FUZZ=ON -DBFSIM_SANITIZE=address,undefined
foreach(target fuzz_scenario fuzz_set fuzz_run)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE bfsim::core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
