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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

# ltldiff::ltlf — the LTLf core, standard library only.
add_library(ltldiff_ltlf INTERFACE)
add_library(ltldiff::ltlf ALIAS ltldiff_ltlf)
set_target_properties(ltldiff_ltlf PROPERTIES EXPORT_NAME ltlf)
target_compile_features(ltldiff_ltlf INTERFACE cxx_std_20)
target_include_directories(ltldiff_ltlf INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# ltldiff::ltldiff — everything.
add_library(ltldiff INTERFACE)
add_library(ltldiff::ltldiff ALIAS ltldiff)
target_link_libraries(ltldiff INTERFACE ltldiff_ltlf Eigen3::Eigen nlohmann_json::nlohmann_json)

# ltldiff::http — the OpenAI-compatible chat model backend (spec/chat_model.hpp), over Debian's
# compiled cpp-httplib. Optional: without it everything else still builds.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(cpp_httplib QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(TARGET PkgConfig::cpp_httplib)
  set(LTLDIFF_HAVE_HTTP ON)
  add_library(ltldiff_http INTERFACE)
  add_library(ltldiff::http ALIAS ltldiff_http)
  set_target_properties(ltldiff_http PROPERTIES EXPORT_NAME http)
  target_link_libraries(ltldiff_http INTERFACE ltldiff PkgConfig::cpp_httplib)
else()
  set(LTLDIFF_HAVE_HTTP OFF)
  message(STATUS "ltldiff: cpp-httplib not found (libcpp-httplib-dev); no ltldiff::http target")
endif()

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
  install(TARGETS ltldiff_ltlf ltldiff EXPORT ltldiffTargets)
  if(LTLDIFF_HAVE_HTTP)
    install(TARGETS ltldiff_http EXPORT ltldiffTargets)
  endif()
  install(EXPORT ltldiffTargets NAMESPACE ltldiff:: DESTINATION ${LTLDIFF_CMAKE_DIR})
  configure_package_config_file(cmake/ltldiffConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ltldiffConfig.cmake INSTALL_DESTINATION ${LTLDIFF_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ltldiffConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/ltldiffConfig.cmake ${PROJECT_BINARY_DIR}/ltldiffConfigVersion.cmake
    DESTINATION ${LTLDIFF_CMAKE_DIR})
  install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ltldiff)
endif()
