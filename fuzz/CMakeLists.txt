# libFuzzer targets (doc/robustness.md). Built only with PMFRAG_BUILD_FUZZ=ON and Clang (the
# "fuzz" preset): every library is compiled with -fsanitize=fuzzer-no-link,address,undefined,
# the targets link libFuzzer's main. Run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PMFRAG_BUILD_FUZZ needs Clang (libFuzzer); use the 'fuzz' preset")
endif()
function(pmfrag_add_fuzzer name source)
  add_executable(${name} ${source} fuzz_support.cpp)
  target_link_libraries(${name} PRIVATE pmfrag::open pmfrag_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE PMFRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
pmfrag_add_fuzzer(fuzz_case fuzz_case.cpp)
pmfrag_add_fuzzer(fuzz_checkpoint fuzz_checkpoint.cpp)
pmfrag_add_fuzzer(fuzz_run_file fuzz_run_file.cpp)
