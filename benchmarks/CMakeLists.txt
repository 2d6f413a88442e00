find_package(benchmark REQUIRED)

foreach(name eval robustness dfa)
  add_executable(bench_${name} ${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE ltldiff::ltldiff benchmark::benchmark ltldiff_strict)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(bench_${name} PRIVATE LTLDIFF_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
