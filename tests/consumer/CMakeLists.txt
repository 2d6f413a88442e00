# A project outside ltldiff that uses it, as a user would: tests/CMakeLists.txt configures,
# builds and runs it against an installed copy (find_package) and against the source tree
# (add_subdirectory), in one of three uses:
#   ltlf      only the LTLf core, on a view of the machine without Eigen and nlohmann_json
#   learning  nn + diffusion only: no nlohmann_json is looked for, no spec target appears
#   all       everything, through ltldiff::ltldiff
cmake_minimum_required(VERSION 3.23)
project(ltldiff_consumer LANGUAGES CXX)

set(USES "all" CACHE STRING "ltlf | learning | all")

if(USES STREQUAL "ltlf")
  # Hide the system prefixes from every find_* call (the compiler and build tool are already
  # found): Eigen and nlohmann_json, installed in /usr, are now out of sight.
  set(CMAKE_IGNORE_PREFIX_PATH /usr /usr/local)
  find_package(Eigen3 QUIET NO_MODULE)
  find_package(nlohmann_json QUIET)
  if(Eigen3_FOUND OR nlohmann_json_FOUND)
    message(FATAL_ERROR "the consumer's view of the machine still shows Eigen or nlohmann_json")
  endif()
endif()

if(LTLDIFF_SOURCE)
  add_subdirectory(${LTLDIFF_SOURCE} ltldiff)
  # A subproject builds no tests, examples or benchmarks of its own.
  foreach(t ltlf_tests ltldiff_demo ltldiff_cli bench_eval)
    if(TARGET ${t})
      message(FATAL_ERROR "ltldiff as a subproject defined its own target ${t}")
    endif()
  endforeach()
elseif(USES STREQUAL "ltlf")
  find_package(ltldiff 0.1 CONFIG REQUIRED COMPONENTS ltlf)
elseif(USES STREQUAL "learning")
  find_package(ltldiff 0.1 CONFIG REQUIRED COMPONENTS nn diffusion)
  if(TARGET ltldiff::spec OR DEFINED nlohmann_json_FOUND)
    message(FATAL_ERROR "find_package(ltldiff COMPONENTS nn diffusion) loaded the spec component")
  endif()
  if(TARGET ltldiff::arm OR DEFINED fcl_FOUND)
    message(FATAL_ERROR "find_package(ltldiff COMPONENTS nn diffusion) looked for the arm's FCL")
  endif()
else()
  find_package(ltldiff 0.1 CONFIG REQUIRED)
endif()

if(USES STREQUAL "ltlf")
  if(TARGET ltldiff::nn OR TARGET ltldiff::spec)
    message(FATAL_ERROR "ltldiff defined components whose dependencies are hidden")
  endif()
  add_executable(consumer ltlf.cpp)
  target_link_libraries(consumer PRIVATE ltldiff::ltlf)
elseif(USES STREQUAL "learning")
  add_executable(consumer learning.cpp)
  target_link_libraries(consumer PRIVATE ltldiff::nn ltldiff::diffusion)
else()
  add_executable(consumer all.cpp)
  target_link_libraries(consumer PRIVATE ltldiff::ltldiff)
endif()
