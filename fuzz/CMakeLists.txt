# libFuzzer targets (clang only): configure with -DOTVEC_FUZZ=ON and CXX=clang++.
foreach(target point_set image engine tidy svg cli)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE otvec::otvec)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_svg PRIVATE otvec::eval)
# The command line's parsing, with CLI11 (header-only).
find_package(CLI11 REQUIRED)
target_sources(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli_options.cpp ${PROJECT_SOURCE_DIR}/tools/help_text.cpp)
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11)
