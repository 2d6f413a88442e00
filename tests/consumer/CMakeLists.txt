# A project outside ltldiff that uses it, as a user would: tests/CMakeLists.txt configures,
# builds and runs it against an installed copy and against the source tree.
cmake_minimum_required(VERSION 3.20)
project(ltldiff_consumer LANGUAGES CXX)

if(LTLDIFF_SOURCE)
  add_subdirectory(${LTLDIFF_SOURCE} ltldiff)
  # A subproject builds no tests, examples or benchmarks of its own.
  foreach(t ltlf_tests ltldiff_demo ltldiff_cli bench_eval)
    if(TARGET ${t})
      message(FATAL_ERROR "ltldiff as a subproject defined its own target ${t}")
    endif()
  endforeach()
else()
  find_package(ltldiff 0.1 CONFIG REQUIRED)
endif()

# Only the LTLf core: standard library only.
add_executable(core_only main.cpp)
target_link_libraries(core_only PRIVATE ltldiff::ltlf)
# Everything.
add_executable(everything main.cpp)
target_link_libraries(everything PRIVATE ltldiff::ltldiff)
target_compile_definitions(everything PRIVATE LTLDIFF_CONSUMER_EVERYTHING)
