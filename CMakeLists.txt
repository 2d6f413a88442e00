cmake_minimum_required(VERSION 3.20)
project(ltldiff VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "LTLf specifications for robot learning and multi-agent diffusion policies")

# Tests, examples, benchmarks and install default ON only when ltldiff is the top-level project;
# a parent that add_subdirectory()s us gets just the targets (and may still set the options).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(LTLDIFF_MAIN_PROJECT ON)
else()
  set(LTLDIFF_MAIN_PROJECT OFF)
endif()
cmake_policy(SET CMP0077 NEW)

option(LTLDIFF_BUILD_TESTS "Build the Catch2 test suite" ${LTLDIFF_MAIN_PROJECT})
option(LTLDIFF_BUILD_EXAMPLES "Build the examples and the ltldiff command-line tool" ${LTLDIFF_MAIN_PROJECT})
option(LTLDIFF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${LTLDIFF_MAIN_PROJECT})
option(LTLDIFF_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
option(LTLDIFF_INSTALL "Generate the install target" ${LTLDIFF_MAIN_PROJECT})

include(GNUInstallDirs)
include(cmake/ltldiff_groups.cmake)

# One INTERFACE target per module, each with only its own dependencies (README, "Using it
# from CMake"):
#   ltldiff::ltlf        the LTLf core                      standard library only
#   ltldiff::spec        task specifications, the generator  + nlohmann_json
#   ltldiff::nn          the MLP, optimisers, safetensors     Eigen
#   ltldiff::trajectory  trajectory traits and predicates     ltlf + Eigen
#   ltldiff::diffusion   schedules, denoiser, regressor, LTLMAG   nn + trajectory
#   ltldiff::arm         arm kinematics, collision, the world, demonstrations
#                                          Eigen + FCL 0.7 + libccd + nlohmann_json
#   ltldiff::policy      chunk policies in the arm world      arm + diffusion
#   ltldiff::experiment  the paper's experiments: cells, tables   policy
#   ltldiff::http        the chat-model backend of spec       spec + cpp-httplib
#   ltldiff::ltldiff     every component that could be built
# A component whose dependency is missing is left out (with a message), so a project that
# add_subdirectory()s ltldiff for the LTLf core needs neither Eigen nor nlohmann_json.
set(LTLDIFF_COMPONENTS "")
function(ltldiff_component name)
  add_library(ltldiff_${name} INTERFACE)
  add_library(ltldiff::${name} ALIAS ltldiff_${name})
  set_target_properties(ltldiff_${name} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(ltldiff_${name} INTERFACE cxx_std_20)
  target_include_directories(ltldiff_${name} INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(ltldiff_${name} INTERFACE ${ARGN})
  set(LTLDIFF_COMPONENTS ${LTLDIFF_COMPONENTS} ${name} PARENT_SCOPE)
endfunction()

# The project's own tests and tools need every dependency; a parent project only those of the
# components it links.
if(LTLDIFF_MAIN_PROJECT)
  set(ltldiff_requirement REQUIRED)
else()
  set(ltldiff_requirement QUIET)
endif()
find_package(Eigen3 3.4 ${ltldiff_requirement} NO_MODULE)
find_package(nlohmann_json 3.10 ${ltldiff_requirement})

ltldiff_component(ltlf)
if(TARGET nlohmann_json::nlohmann_json)
  ltldiff_component(spec ltldiff_ltlf nlohmann_json::nlohmann_json)
endif()
if(TARGET Eigen3::Eigen)
  ltldiff_component(nn Eigen3::Eigen)
  ltldiff_component(trajectory ltldiff_ltlf Eigen3::Eigen)
  ltldiff_component(diffusion ltldiff_nn ltldiff_trajectory)
endif()
# The arm world's collision queries run on FCL (over libccd); only this component looks for them.
# Its demonstration manifests are JSON (nlohmann_json).
find_package(ccd ${ltldiff_requirement})
find_package(fcl 0.7 ${ltldiff_requirement})
if(TARGET Eigen3::Eigen AND TARGET fcl AND TARGET ccd AND TARGET nlohmann_json::nlohmann_json)
  ltldiff_component(arm ltldiff_ltlf Eigen3::Eigen fcl ccd nlohmann_json::nlohmann_json)
elseif(TARGET Eigen3::Eigen)
  message(STATUS "ltldiff: FCL 0.7, libccd or nlohmann_json not found (libfcl-dev, libccd-dev, nlohmann-json3-dev); no ltldiff::arm target")
endif()

# Policies that act in the arm world (action chunks, training from demonstration folders,
# batched closed-loop rollouts) and the paper's experiments on them (cells, tables, charts).
if(TARGET ltldiff_arm AND TARGET ltldiff_diffusion)
  ltldiff_component(policy ltldiff_arm ltldiff_diffusion)
  ltldiff_component(experiment ltldiff_policy)
endif()

# ltldiff::http — the OpenAI-compatible chat model backend (spec/chat_model.hpp), over Debian's
# compiled cpp-httplib. Optional: without it everything else still builds.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(cpp_httplib QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(TARGET PkgConfig::cpp_httplib AND TARGET ltldiff_spec)
  ltldiff_component(http ltldiff_spec PkgConfig::cpp_httplib)
else()
  message(STATUS "ltldiff: cpp-httplib not found (libcpp-httplib-dev); no ltldiff::http target")
endif()

# ltldiff::ltldiff — everything that was built.
add_library(ltldiff INTERFACE)
add_library(ltldiff::ltldiff ALIAS ltldiff)
foreach(c IN LISTS LTLDIFF_COMPONENTS)
  target_link_libraries(ltldiff INTERFACE ltldiff_${c})
endforeach()
message(STATUS "ltldiff: components ${LTLDIFF_COMPONENTS}")

if(LTLDIFF_MAIN_PROJECT)
  find_program(LTLDIFF_CCACHE ccache)
  if(LTLDIFF_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${LTLDIFF_CCACHE})
  endif()
endif()

# Strict warnings for the project's own programs only; never part of the exported targets.
add_library(ltldiff_strict INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ltldiff_strict INTERFACE -Wall -Wextra -Wpedantic -Werror)
elseif(MSVC)
  target_compile_options(ltldiff_strict INTERFACE /W4 /WX)
endif()

# The command-line tool and the benchmarks may be compiled for this machine's instruction set
# (AVX2/AVX-512 where present), as a user's release build of their own program would be: the
# experiment grid's wall time is training time (docs/performance.md). On in the release preset.
option(LTLDIFF_NATIVE "Compile the ltldiff tool and the benchmarks with -march=native" OFF)
add_library(ltldiff_native INTERFACE)
if(LTLDIFF_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # GCC 12 with -march=native: its own AVX-512 intrinsics (_mm512_undefined_*) trip
  # -W(maybe-)uninitialized, and Eigen's fixed-size products in the arm code -Warray-bounds.
  target_compile_options(ltldiff_native INTERFACE -march=native
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized -Wno-array-bounds>)
endif()

# The data folder's absolute path lives in this one small object, so no other test or benchmark
# source depends on where the tree was cloned: with CCACHE_BASEDIR set (.ci/run does), ccache
# reuses their objects in any clone.
if(LTLDIFF_BUILD_TESTS OR LTLDIFF_BUILD_BENCHMARKS)
  add_library(ltldiff_test_data OBJECT tests/support/data_dir.cpp)
  target_compile_definitions(ltldiff_test_data PRIVATE LTLDIFF_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_libraries(ltldiff_test_data PRIVATE ltldiff_strict)
  target_compile_features(ltldiff_test_data PRIVATE cxx_std_20)
endif()

if(LTLDIFF_BUILD_EXAMPLES)
  add_subdirectory(examples)
  add_subdirectory(tools)
endif()
if(LTLDIFF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LTLDIFF_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(LTLDIFF_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(LTLDIFF_INSTALL)
  include(CMakePackageConfigHelpers)
  set(LTLDIFF_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/ltldiff)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # One export file per component, so the package config loads (and finds the dependencies
  # of) only the components a consumer asks for.
  foreach(c IN LISTS LTLDIFF_COMPONENTS)
    install(TARGETS ltldiff_${c} EXPORT ltldiff_${c}_targets)
    install(EXPORT ltldiff_${c}_targets NAMESPACE ltldiff:: DESTINATION ${LTLDIFF_CMAKE_DIR}
            FILE ltldiff-${c}-targets.cmake)
  endforeach()
  # ltldiff::ltldiff is made by the package config from the components it loads.
  configure_package_config_file(cmake/ltldiffConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ltldiffConfig.cmake INSTALL_DESTINATION ${LTLDIFF_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ltldiffConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/ltldiffConfig.cmake ${PROJECT_BINARY_DIR}/ltldiffConfigVersion.cmake
    DESTINATION ${LTLDIFF_CMAKE_DIR})
  install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ltldiff)
endif()
