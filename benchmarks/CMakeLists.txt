find_package(benchmark REQUIRED)

add_executable(bench_eval eval.cpp)
target_link_libraries(bench_eval PRIVATE ltldiff::ltldiff benchmark::benchmark ltldiff_strict)
target_include_directories(bench_eval PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_eval PRIVATE LTLDIFF_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
