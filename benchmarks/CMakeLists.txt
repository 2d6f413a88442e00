find_package(benchmark REQUIRED)

# The network and smooth-robustness benchmarks measure this machine: with LTLDIFF_NATIVE (the
# release preset) they are compiled for its instruction set, as the ltldiff tool is and as a
# user's release build of their own program would be. The others are built portably (their
# figures in docs/performance.md were taken so).
foreach(name eval robustness dfa ref_ddpm ref_train arm world policy)
  add_executable(bench_${name} ${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE ltldiff::ltldiff benchmark::benchmark
                        ltldiff_test_data ltldiff_strict)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endforeach()
foreach(name ref_ddpm ref_train robustness)
  target_link_libraries(bench_${name} PRIVATE ltldiff_native)
endforeach()
