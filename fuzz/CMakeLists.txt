# libFuzzer targets (clang only): configure with -DOTVEC_FUZZ=ON and CXX=clang++.
foreach(target point_set image engine tidy)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE otvec::otvec)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
