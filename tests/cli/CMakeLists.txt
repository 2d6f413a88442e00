if(TARGET ltldiff_cli)
  # A small demonstration dataset for `inspect` and `render` (the generator's stand-in).
  add_executable(ltldiff_write_sample_dataset write_sample_dataset.cpp)
  target_link_libraries(ltldiff_write_sample_dataset PRIVATE ltldiff::arm ltldiff_strict)
  target_include_directories(ltldiff_write_sample_dataset PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
           $<TARGET_FILE:ltldiff_cli> ${PROJECT_SOURCE_DIR}/data ${PROJECT_VERSION}
           $<TARGET_FILE:ltldiff_write_sample_dataset>)
  add_test(NAME demo COMMAND ltldiff_demo)
  set_tests_properties(demo PROPERTIES PASS_REGULAR_EXPRESSION "satisfied.*violated")
endif()
# Registered here, not in examples/: that directory is added before enable_testing(). A short
# run that checks the program goes end to end, not the rates.
if(TARGET ltldiff_two_agent)
  add_test(NAME two_agent_example COMMAND ltldiff_two_agent --steps 300 --samples 50
           --svg ${CMAKE_CURRENT_BINARY_DIR}/two_agent_test.svg)
  set_tests_properties(two_agent_example PROPERTIES
    PASS_REGULAR_EXPRESSION "guided \\(LTLMAG, xi [0-9.]+\\): satisfaction [0-9.]+")
endif()
