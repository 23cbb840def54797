add_executable(bench_speed bench_speed.c)
target_include_directories(bench_speed PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(bench_speed PRIVATE segcrush_core)
