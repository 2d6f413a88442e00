if(TARGET ltldiff_cli)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
           $<TARGET_FILE:ltldiff_cli> ${PROJECT_SOURCE_DIR}/data)
  add_test(NAME demo COMMAND ltldiff_demo)
  set_tests_properties(demo PROPERTIES PASS_REGULAR_EXPRESSION "satisfied.*violated")
endif()
