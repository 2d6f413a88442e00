add_executable(ltldiff_demo demo.cpp)
target_link_libraries(ltldiff_demo PRIVATE ltldiff::ltldiff ltldiff_strict)

add_executable(ltldiff_two_agent two_agent_guidance.cpp)
target_link_libraries(ltldiff_two_agent PRIVATE ltldiff::ltldiff ltldiff_strict)
# The toy task is the tests' fixture; the example trains and samples on the same one. Numbers
# are read by the command-line tool's reader.
target_include_directories(ltldiff_two_agent PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                           ${PROJECT_SOURCE_DIR}/tools/common)
