add_library(sc_test_support STATIC support.c)
target_include_directories(sc_test_support PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sc_test_support PUBLIC segcrush_core)

foreach(t shortest expr bmatrix speed heun_parity invariants logistic failure jacobian ark_order step_control netcdf parity_closed_form pressure_steady shock breakage rates triggers timeloop tribreak shearbox checkpoint stability nvector_ops sparse erk_sum)
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE sc_test_support)
  add_test(NAME ${t} COMMAND test_${t} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# these read run.nc themselves, as any reader would (segcrush loads NetCDF through its module)
target_link_libraries(test_netcdf PRIVATE PkgConfig::NETCDF)
target_link_libraries(test_checkpoint PRIVATE PkgConfig::NETCDF)

# the command line's heap (src/cli/heap.c), in processes of its own
add_executable(test_heap test_heap.c ${CMAKE_SOURCE_DIR}/src/cli/heap.c)
target_include_directories(test_heap PRIVATE ${CMAKE_SOURCE_DIR}/src)
add_test(NAME heap COMMAND test_heap)
set_tests_properties(heap PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:segcrush>)

# the in-memory API through libsegcrush.so and its public header alone
add_executable(test_api test_api.c)
target_link_libraries(test_api PRIVATE segcrush_shared m)
add_test(NAME api COMMAND test_api ${CMAKE_SOURCE_DIR}/cases WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/api_work)
add_executable(test_system_api test_system_api.c)
target_link_libraries(test_system_api PRIVATE segcrush_shared m)
add_test(NAME system_api COMMAND test_system_api)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/api_work)

# Not in sanitizer builds: there the library also exports what the
# sanitizers generate (UBSan's type information of C++ functions), and it
# needs their runtime loaded first, which python3 and a user's program built
# without them do not have; the library itself is tested there by test_api.
if(NOT (SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ))
# libsegcrush.so exports exactly the functions segcrush.h declares SC_API
add_test(NAME shlib_exports COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.sh $<TARGET_FILE:segcrush_shared>
                                         ${CMAKE_SOURCE_DIR}/include/segcrush/segcrush.h $<TARGET_FILE:segcrush>)
# the Python module (src/python/segcrush) with pytest, from build/python as
# PYTHONPATH=build/python finds it; Debian's python3 (scripts/install-deps)
add_test(NAME python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python PROPERTIES ENVIRONMENT
  "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;SEGCRUSH_CLI=$<TARGET_FILE:segcrush>;SEGCRUSH_CASES=${CMAKE_SOURCE_DIR}/cases;SEGCRUSH_SOURCE=${CMAKE_SOURCE_DIR}")

# cmake --install into a scratch prefix; programs built against it through
# pkg-config and find_package, the installed CLI and Python module
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
endif()

# every number of the text tables of real runs read back (against run.nc and the run itself)
add_executable(test_roundtrip test_roundtrip.c)
target_link_libraries(test_roundtrip PRIVATE sc_test_support PkgConfig::NETCDF)
add_test(NAME roundtrip COMMAND test_roundtrip ${CMAKE_SOURCE_DIR}/cases WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_executable(test_stiff test_stiff.c)
target_link_libraries(test_stiff PRIVATE sc_test_support)
add_test(NAME stiff COMMAND test_stiff ${CMAKE_SOURCE_DIR}/cases/stiff)

add_test(NAME layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh)
add_test(NAME resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:segcrush>)
add_test(NAME files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/files_test.sh $<TARGET_FILE:segcrush>)
add_test(NAME modules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/modules_test.sh $<TARGET_FILE:segcrush>)

# dotted keys with list indices: the resolver, and --set through it
add_executable(test_ykey test_ykey.c)
target_link_libraries(test_ykey PRIVATE sc_test_support)
add_test(NAME ykey COMMAND test_ykey WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_executable(test_hqr test_hqr.c)
target_link_libraries(test_hqr PRIVATE sc_test_support)
add_test(NAME hqr COMMAND test_hqr ${CMAKE_SOURCE_DIR}/cases/thesis)
add_test(NAME diskfull COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/diskfull_test.sh $<TARGET_FILE:segcrush>)
set_tests_properties(diskfull PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:segcrush>)
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:segcrush> --mpi ${MPIEXEC_EXECUTABLE})
endif()

add_test(NAME python_example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_example_test.sh $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR})
set_tests_properties(python_example PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME lowmem COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lowmem_test.sh $<TARGET_FILE:segcrush>)
set_tests_properties(lowmem PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME sweep_signal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_signal_test.sh $<TARGET_FILE:segcrush>)
add_test(NAME json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/json_test.sh $<TARGET_FILE:segcrush>)
add_test(NAME lock COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lock_test.sh $<TARGET_FILE:segcrush>)

# the command blocks of README.md and docs/ run as shown, their shown output
# compared with what they print (tests/docs_test.py); every text of every
# kind of picture within its room, for the longest names of cases/ and for
# longer ones (tests/plots_test.py). Both with Debian's python3.
if(EXISTS /usr/bin/python3)
  add_test(NAME docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  add_test(NAME plots COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.py $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR})
  set_tests_properties(plots PROPERTIES SKIP_RETURN_CODE 77)
  # plot --frames: --every, the animated GIF's frames and size, the x axis over the box, u_s in each heading
  add_test(NAME frames COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/frames_test.py $<TARGET_FILE:segcrush>)
  set_tests_properties(frames PROPERTIES SKIP_RETURN_CODE 77)
  # the facts case headers state, each checked by running the case
  add_test(NAME observables COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/observables_test.py $<TARGET_FILE:segcrush>)
  add_test(NAME cases COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cases_test.py $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR}/cases)
endif()

# test_stability computes its reference eigenvalues with LAPACK itself (the
# core loads LAPACK only through segcrush_lapack.so)
target_link_libraries(test_stability PRIVATE PkgConfig::LAPACKE)

# laws as expressions and the named families, with the scenes of cases/laws
add_executable(test_laws test_laws.c)
target_link_libraries(test_laws PRIVATE sc_test_support)
add_test(NAME laws COMMAND test_laws ${CMAKE_SOURCE_DIR}/cases/laws WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# segcrush fit against synthetic data made in the test (src/fit/)
add_executable(test_fit test_fit.c)
target_link_libraries(test_fit PRIVATE sc_test_support)
add_test(NAME fit COMMAND test_fit WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fit_work)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fit_work)
add_test(NAME fit_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_test.sh $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR})
# a sweep's process holds no member's scene beyond the one it builds
add_test(NAME sweep_memory COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_memory_test.sh $<TARGET_FILE:segcrush>)
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME fit_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit_test.sh $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR} --mpi ${MPIEXEC_EXECUTABLE})
endif()
# fit --plot: the pictures' numbers (residuals.csv recomputed from the data and best/) and the pictures
if(EXISTS /usr/bin/python3)
  add_test(NAME fit_plot COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fit_plot_test.py $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR})
  set_tests_properties(fit_plot PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Under the sanitizers every test (this stays last: it sees the tests
# registered above it), and every segcrush the shell tests start,
# runs with the runtime options of SC_SANITIZE_TEST_ENV (CMakeLists.txt).
if(SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ)
  get_property(sc_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${sc_tests} PROPERTIES ENVIRONMENT "${SC_SANITIZE_TEST_ENV}")
  if(TEST docs)
    set_tests_properties(docs PROPERTIES ENVIRONMENT "${SC_SANITIZE_TEST_ENV};SEGCRUSH_DOCS_SANITIZED=1")
  endif()
endif()
