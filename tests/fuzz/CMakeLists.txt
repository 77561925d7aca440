# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DBFSIM_FUZZ=ON -DBFSIM_SANITIZE=address,undefined
foreach(target fuzz_scenario fuzz_set fuzz_run fuzz_yaml)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE bfsim::core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# fuzz_yaml compares the reader's two YAML readers: it sees src/scenario's internal tree and yaml-cpp.
target_include_directories(fuzz_yaml PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(fuzz_yaml PRIVATE yaml-cpp)
