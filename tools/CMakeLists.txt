# The ltldiff command-line tool: main.cpp dispatches to one file per command in commands/.
add_executable(ltldiff_cli ltldiff/main.cpp ltldiff/args.cpp
  ltldiff/commands/parse.cpp ltldiff/commands/check.cpp ltldiff/commands/embed.cpp
  ltldiff/commands/robustness.cpp ltldiff/commands/monitor.cpp ltldiff/commands/dfa.cpp
  ltldiff/commands/equiv.cpp ltldiff/commands/lint.cpp ltldiff/commands/tensors.cpp
  ltldiff/commands/generate.cpp ltldiff/commands/arm.cpp
  ltldiff/commands/task.cpp
  ltldiff/commands/gen_data.cpp ltldiff/commands/inspect.cpp ltldiff/commands/render.cpp
  ltldiff/commands/experiment.cpp)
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
