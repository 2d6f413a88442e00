# libFuzzer targets (clang): the formula parser, both trace readers, the specification reader
# the safetensors reader and the .npy reader. Each also checks a
# property on every input it accepts (print/parse round trip, evaluator agreement).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LTLDIFF_BUILD_FUZZERS needs clang (use the 'fuzz' preset)")
endif()

set(LTLDIFF_FUZZ_RUNS 200000 CACHE STRING "Executions per fuzz target in the bounded ctest runs")

foreach(target parse trace_csv trace_string spec safetensors npy)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ltldiff::ltldiff ltldiff_strict)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=all)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  # New inputs go to a work corpus in the build tree; the seed corpus in the repo is read only.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME fuzz_${target}
           COMMAND fuzz_${target} -runs=${LTLDIFF_FUZZ_RUNS} -max_len=2048 -timeout=10
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz)
endforeach()
