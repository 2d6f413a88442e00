find_package(benchmark REQUIRED)

# Benchmarks measure this machine: by default they are compiled for its instruction set
# (AVX2/AVX-512 where present), as a user's release build of their own program would be.
option(LTLDIFF_BENCH_NATIVE "Compile the benchmarks with -march=native" ON)

foreach(name eval robustness dfa ref_ddpm ref_train arm world policy)
  add_executable(bench_${name} ${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE ltldiff::ltldiff benchmark::benchmark
                        ltldiff_test_data ltldiff_strict)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endforeach()
if(LTLDIFF_BENCH_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # GCC 12's own AVX-512 intrinsics (_mm512_undefined_*) trip -W(maybe-)uninitialized.
  foreach(name ref_ddpm ref_train)
    target_compile_options(bench_${name} PRIVATE -march=native
                           $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized>)
  endforeach()
  # The smooth robustness kernels are plain loops written for the auto-vectoriser.
  target_compile_options(bench_robustness PRIVATE -march=native)
endif()
