add_library(sc_test_support STATIC support.c)
target_include_directories(sc_test_support PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sc_test_support PUBLIC segcrush_core)

foreach(t shortest bmatrix speed heun_parity invariants logistic failure jacobian ark_order netcdf parity_closed_form pressure_steady shock breakage rates triggers timeloop tribreak shearbox checkpoint stability nvector_ops)
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE sc_test_support)
  add_test(NAME ${t} COMMAND test_${t} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# these read run.nc themselves, as any reader would (segcrush loads NetCDF through its module)
target_link_libraries(test_netcdf PRIVATE PkgConfig::NETCDF)
target_link_libraries(test_checkpoint PRIVATE PkgConfig::NETCDF)

add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:segcrush>)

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

# the command blocks of README.md and docs/ run as shown, their shown output
# compared with what they print (tests/docs_test.py); every text of every
# kind of picture within its room, for the longest names of cases/ and for
# longer ones (tests/plots_test.py). Both with Debian's python3.
if(EXISTS /usr/bin/python3)
  add_test(NAME docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  add_test(NAME plots COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.py $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR})
  set_tests_properties(plots PROPERTIES SKIP_RETURN_CODE 77)
  # the facts case headers state, each checked by running the case
  add_test(NAME cases COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cases_test.py $<TARGET_FILE:segcrush> ${CMAKE_SOURCE_DIR}/cases)
endif()

# Under the sanitizers every test, and every segcrush the shell tests start,
# runs with the runtime options of SC_SANITIZE_TEST_ENV (CMakeLists.txt).
if(SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ)
  get_property(sc_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${sc_tests} PROPERTIES ENVIRONMENT "${SC_SANITIZE_TEST_ENV}")
endif()

# test_stability computes its reference eigenvalues with LAPACK itself (the
# core loads LAPACK only through segcrush_lapack.so)
target_link_libraries(test_stability PRIVATE PkgConfig::LAPACKE)
