add_executable(ltldiff_demo demo.cpp)
target_link_libraries(ltldiff_demo PRIVATE ltldiff::ltldiff ltldiff_strict)

