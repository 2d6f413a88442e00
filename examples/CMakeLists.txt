add_executable(ltldiff_demo demo.cpp)
target_link_libraries(ltldiff_demo PRIVATE ltldiff::ltldiff ltldiff_strict)

add_executable(ltldiff_two_agent two_agent_guidance.cpp)
target_link_libraries(ltldiff_two_agent PRIVATE ltldiff::ltldiff ltldiff_strict)
target_include_directories(ltldiff_two_agent PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
