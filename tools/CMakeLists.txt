# The ltldiff command-line tool: main.cpp dispatches to one file per command in commands/.
add_executable(ltldiff_cli ltldiff/main.cpp ltldiff/args.cpp
  ltldiff/commands/parse.cpp ltldiff/commands/check.cpp ltldiff/commands/embed.cpp
  ltldiff/commands/robustness.cpp ltldiff/commands/monitor.cpp ltldiff/commands/dfa.cpp
  ltldiff/commands/equiv.cpp ltldiff/commands/lint.cpp ltldiff/commands/tensors.cpp
  ltldiff/commands/generate.cpp ltldiff/commands/arm.cpp
  ltldiff/commands/task.cpp
  ltldiff/commands/gen_data.cpp ltldiff/commands/inspect.cpp ltldiff/commands/render.cpp
  ltldiff/commands/experiment.cpp)
# The experiment cache's key: a fingerprint of the library's headers and of what else decides
# the bits (compiler, build type, Eigen), remade whenever a header changes. The header list is
# a file rewritten when it changes, so removing or renaming a header remakes it too.
file(GLOB_RECURSE ltldiff_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/ltldiff/*.hpp)
set(ltldiff_header_list ${CMAKE_CURRENT_BINARY_DIR}/generated/ltldiff_headers.txt)
string(REPLACE ";" "\n" ltldiff_header_lines "${ltldiff_headers}")
file(CONFIGURE OUTPUT ${ltldiff_header_list} CONTENT "${ltldiff_header_lines}\n")
set(ltldiff_fingerprint ${CMAKE_CURRENT_BINARY_DIR}/generated/source_fingerprint.cpp)
set(ltldiff_build_key "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} Eigen ${Eigen3_VERSION}")
add_custom_command(OUTPUT ${ltldiff_fingerprint}
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${ltldiff_fingerprint}
          "-DBUILD=${ltldiff_build_key}" -P ${PROJECT_SOURCE_DIR}/cmake/source_fingerprint.cmake
  DEPENDS ${ltldiff_headers} ${ltldiff_header_list}
          ${PROJECT_SOURCE_DIR}/cmake/source_fingerprint.cmake
  COMMENT "Fingerprinting the library's headers")
# Its own translation unit: a new fingerprint recompiles this line only, and the other sources'
# command lines stay those of every other build of them (ccache hits across presets).
target_sources(ltldiff_cli PRIVATE ${ltldiff_fingerprint})
set_target_properties(ltldiff_cli PROPERTIES OUTPUT_NAME ltldiff)
target_link_libraries(ltldiff_cli PRIVATE ltldiff::ltlf ltldiff::spec ltldiff::nn ltldiff::arm
                      ltldiff::experiment ltldiff_strict ltldiff_native)
target_include_directories(ltldiff_cli PRIVATE common)
target_compile_definitions(ltldiff_cli PRIVATE LTLDIFF_VERSION="${PROJECT_VERSION}")
if(TARGET ltldiff::http)
  target_link_libraries(ltldiff_cli PRIVATE ltldiff::http)
  target_compile_definitions(ltldiff_cli PRIVATE LTLDIFF_HAVE_HTTP=1)
endif()
if(LTLDIFF_INSTALL)
  install(TARGETS ltldiff_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
