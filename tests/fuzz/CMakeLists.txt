# libFuzzer targets (SEGCRUSH_FUZZ=ON, clang). How to run them:
# docs/fuzzing.md; CI runs each for a minute (scripts/sanitize).
foreach(t scene csvgrid)
  add_executable(fuzz_${t} fuzz_${t}.c)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${t} PRIVATE segcrush_core)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  # The seeds and every input that once failed (tests/fuzz/regress/<target>/)
  # run again as an ordinary test: libFuzzer given files runs each once.
  # (Configure again after adding a file.)
  file(GLOB sc_regress ${CMAKE_CURRENT_SOURCE_DIR}/seeds/* ${CMAKE_CURRENT_SOURCE_DIR}/regress/${t}/*)
  add_test(NAME fuzz_regress_${t} COMMAND fuzz_${t} -rss_limit_mb=2048 ${sc_regress}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
endforeach()
# the checkpoint reader (seeds: real checkpoints) and the sweep reader (its
# seeds and their base scene, which it reads from the working directory)
foreach(t checkpoint sweep)
  add_executable(fuzz_${t} fuzz_${t}.c)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${t} PRIVATE segcrush_core)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  file(GLOB sc_regress ${CMAKE_CURRENT_SOURCE_DIR}/${t}_seeds/* ${CMAKE_CURRENT_SOURCE_DIR}/regress/${t}/*)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${t}_run)
  file(COPY ${CMAKE_CURRENT_SOURCE_DIR}/sweep_seeds/base.yaml DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/${t}_run)
  add_test(NAME fuzz_regress_${t} COMMAND fuzz_${t} -rss_limit_mb=2048 ${sc_regress}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${t}_run)
endforeach()
get_property(sc_tests DIRECTORY PROPERTY TESTS)
if(sc_tests)
  set_tests_properties(${sc_tests} PROPERTIES ENVIRONMENT "${SC_SANITIZE_TEST_ENV}")
endif()
