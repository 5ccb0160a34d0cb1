# C++ checks run by tests/test_cpp_example.py against an installed screwkit.
cmake_minimum_required(VERSION 3.18)
project(screwkit_cpp_tests LANGUAGES CXX)
find_package(screwkit 0.1 REQUIRED)
add_executable(test_no_alloc test_no_alloc.cpp)
target_link_libraries(test_no_alloc PRIVATE screwkit::screwkit)
# an internal header of the library, tested from the source tree
add_executable(test_atan2 test_atan2.cpp)
target_include_directories(test_atan2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../cpp/src)
target_link_libraries(test_atan2 PRIVATE screwkit::screwkit)
