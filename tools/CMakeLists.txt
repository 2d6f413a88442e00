# The ltldiff command-line tool, git-style: `ltldiff` runs the LTLf commands itself and links
# the standard library alone, so it starts in about 2.4 ms; the commands of the arm world
# (FCL, libccd) and `generate` (cpp-httplib with OpenSSL and brotli) run in helper executables
# that `ltldiff` executes with the same arguments (ltldiff/command.hpp). One file per command in
# commands/; the commands of one executable compile as one translation unit.
add_library(ltldiff_cli_common OBJECT ltldiff/tool.cpp ltldiff/args.cpp)
# Where an installed ltldiff finds its helpers, relative to its own folder (bin/ → libexec/ltldiff/);
# in the build tree they lie beside it.
file(RELATIVE_PATH ltldiff_helper_dir ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/ltldiff)
target_compile_definitions(ltldiff_cli_common PUBLIC LTLDIFF_VERSION="${PROJECT_VERSION}"
                           PRIVATE LTLDIFF_HELPER_DIR="${ltldiff_helper_dir}")
target_include_directories(ltldiff_cli_common PUBLIC common)
target_link_libraries(ltldiff_cli_common PUBLIC ltldiff::ltlf ltldiff_strict ltldiff_native)

add_executable(ltldiff_cli ltldiff/main.cpp)
ltldiff_add_groups(ltldiff_cli
  ltldiff/commands/parse.cpp ltldiff/commands/check.cpp ltldiff/commands/embed.cpp
  ltldiff/commands/robustness.cpp ltldiff/commands/monitor.cpp ltldiff/commands/dfa.cpp
  ltldiff/commands/equiv.cpp ltldiff/commands/lint.cpp ltldiff/commands/tensors.cpp)
set_target_properties(ltldiff_cli PROPERTIES OUTPUT_NAME ltldiff)
target_link_libraries(ltldiff_cli PRIVATE ltldiff_cli_common ltldiff::spec ltldiff::nn)

add_executable(ltldiff_arm_helper ltldiff/helpers/arm.cpp)
ltldiff_add_groups(ltldiff_arm_helper
  ltldiff/commands/arm.cpp ltldiff/commands/task.cpp ltldiff/commands/gen_data.cpp
  ltldiff/commands/inspect.cpp ltldiff/commands/render.cpp ltldiff/commands/experiment.cpp)
set_target_properties(ltldiff_arm_helper PROPERTIES OUTPUT_NAME ltldiff-arm)
target_link_libraries(ltldiff_arm_helper PRIVATE ltldiff_cli_common ltldiff::arm
                      ltldiff::experiment)

add_executable(ltldiff_generate_helper ltldiff/helpers/generate.cpp ltldiff/commands/generate.cpp)
set_target_properties(ltldiff_generate_helper PROPERTIES OUTPUT_NAME ltldiff-generate)
target_link_libraries(ltldiff_generate_helper PRIVATE ltldiff_cli_common ltldiff::spec)
if(TARGET ltldiff::http)
  target_link_libraries(ltldiff_generate_helper PRIVATE ltldiff::http)
  target_compile_definitions(ltldiff_generate_helper PRIVATE LTLDIFF_HAVE_HTTP=1)
endif()
# Building `ltldiff` builds the helpers it runs (the README's demo builds --target ltldiff_cli).
add_dependencies(ltldiff_cli ltldiff_arm_helper ltldiff_generate_helper)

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
target_sources(ltldiff_arm_helper PRIVATE ${ltldiff_fingerprint})

if(LTLDIFF_INSTALL)
  install(TARGETS ltldiff_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS ltldiff_arm_helper ltldiff_generate_helper
          RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ltldiff)
endif()
