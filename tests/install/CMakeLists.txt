# A user's project: find_package(segcrush) and the imported target, from C and C++.
cmake_minimum_required(VERSION 3.18)
project(hello_segcrush C CXX)
find_package(segcrush 0.1 REQUIRED)
add_executable(hello hello.c)
target_link_libraries(hello PRIVATE segcrush::segcrush)
add_executable(hello_cxx hello.cc)
target_link_libraries(hello_cxx PRIVATE segcrush::segcrush)
