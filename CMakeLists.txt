cmake_minimum_required(VERSION 3.18)
project(segcrush VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# C++ only for src/output/shortest.cc (std::to_chars, the shortest round-trip
# text of a double), linked statically (-static-libstdc++ below).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
option(SEGCRUSH_WERROR "treat warnings as errors (CI)" OFF)
add_compile_options(-Wall -Wextra)
if(SEGCRUSH_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizer and fuzzing builds (docs/fuzzing.md). SEGCRUSH_SANITIZE builds
# everything, tests included, with AddressSanitizer (and LeakSanitizer) and
# UndefinedBehaviorSanitizer, any report fatal; ctest then runs with the
# options and suppressions of tests/sanitize. SEGCRUSH_FUZZ (clang only)
# adds libFuzzer's coverage instrumentation and builds the targets in
# tests/fuzz; it implies SEGCRUSH_SANITIZE.
option(SEGCRUSH_SANITIZE "build with ASan + UBSan (any report is fatal)" OFF)
option(SEGCRUSH_FUZZ "build the libFuzzer targets in tests/fuzz (clang; implies SEGCRUSH_SANITIZE)" OFF)
if(SEGCRUSH_FUZZ AND NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEGCRUSH_FUZZ needs clang (libFuzzer): configure with CC=clang")
endif()
if(SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ)
  set(SC_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${SC_SANITIZE_FLAGS})
  add_link_options(${SC_SANITIZE_FLAGS})
  # what every test runs with (tests/CMakeLists.txt): any report ends the
  # process with a failure; LeakSanitizer skips only the libraries' own
  # leaks that tests/sanitize/lsan.supp lists
  set(SC_SANITIZE_TEST_ENV
    "ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
    "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/sanitize/lsan.supp:print_suppressions=0")
endif()
if(SEGCRUSH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(SUNDIALS REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
# MPI is optional: with it, `mpirun -n N segcrush sweep ...` deals members to ranks.
option(SEGCRUSH_MPI "build the MPI dealer of segcrush sweep when MPI is found" ON)
if(SEGCRUSH_MPI)
  find_package(MPI COMPONENTS C)
endif()

# The default scene is cases/default.yaml, compiled in as bytes.
file(READ ${CMAKE_SOURCE_DIR}/cases/default.yaml SC_DEFAULT_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," SC_DEFAULT_BYTES "${SC_DEFAULT_HEX}")
file(WRITE ${CMAKE_BINARY_DIR}/generated/default_scene.h
  "/* generated from cases/default.yaml */\nstatic const unsigned char sc_default_scene[] = {${SC_DEFAULT_BYTES}};\n")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/default.yaml)

# What both the core and the picture module need (position-independent, as
# the module is a shared object).
add_library(segcrush_common OBJECT src/config/config.c src/output/paths.c)
set_target_properties(segcrush_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(segcrush_common PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(segcrush_common PRIVATE _POSIX_C_SOURCE=200809L)

# The modules (src/output/module.h): NetCDF (with HDF5 and what libnetcdf
# brings: curl, GnuTLS, Kerberos, LDAP, ICU) and PLplot are loaded only by a
# run that writes run.nc or a checkpoint, reads one, or draws, so neither
# the core nor the executables link them. They are built beside segcrush,
# where the loader looks for them; only their table is exported.
add_library(segcrush_netcdf MODULE src/output/netcdf_run.c src/output/netcdf_checkpoint.c)
target_link_libraries(segcrush_netcdf PRIVATE PkgConfig::NETCDF)
add_library(segcrush_plot MODULE src/output/plot.c src/output/lines.c src/output/plot_module.c
                                 $<TARGET_OBJECTS:segcrush_common>)
target_link_libraries(segcrush_plot PRIVATE PkgConfig::PLPLOT m)
add_library(segcrush_lapack MODULE src/numerics/lapack_module.c) # dgeev: the exact speed's fallback (speed.c)
target_link_libraries(segcrush_lapack PRIVATE PkgConfig::LAPACKE)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
add_library(segcrush_expr MODULE src/physics/expr_module.c) # muparser: the expressions of a scene's laws (expr.h)
target_link_libraries(segcrush_expr PRIVATE PkgConfig::MUPARSER)
set(SC_MODULES segcrush_netcdf segcrush_plot segcrush_lapack segcrush_expr)
if(MPI_C_FOUND) # MPI likewise, for `segcrush sweep` under mpirun only (src/sweep/mpi_module.h)
  add_library(segcrush_mpi MODULE src/sweep/sweep_mpi.c)
  target_link_libraries(segcrush_mpi PRIVATE MPI::MPI_C)
  list(APPEND SC_MODULES segcrush_mpi)
endif()
foreach(mod ${SC_MODULES})
  set_target_properties(${mod} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
                                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(${mod} PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(${mod} PRIVATE _POSIX_C_SOURCE=200809L)
  if(NOT (SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ)) # the sanitizers' runtime comes from the executable
    target_link_options(${mod} PRIVATE -Wl,--no-undefined)
  endif()
endforeach()

add_library(segcrush_core STATIC
  $<TARGET_OBJECTS:segcrush_common>
  src/scene/ynode.c
  src/scene/csvgrid.c
  src/scene/keys.c
  src/scene/check.c
  src/scene/scene.c
  src/scene/read_species.c
  src/scene/read_flux_params.c
  src/scene/read_grid_initial.c
  src/scene/read_velocity.c
  src/scene/read_solver_time.c
  src/scene/read_output.c
  src/scene/read_breakage.c
  src/scene/read_sweep.c
  src/scene/read_expr.c
  src/physics/velocity.c
  src/physics/asymmetric.c
  src/physics/bmatrix.c
  src/physics/segregation.c
  src/physics/diffusion.c
  src/physics/pressure.c
  src/physics/breakage.c
  src/physics/rates.c
  src/physics/expr.c
  src/numerics/speed.c
  src/numerics/hqr.c
  src/numerics/kt.c
  src/numerics/fdjac.c
  src/integrate/integrator.c
  src/integrate/cvode_bdf.c
  src/integrate/sparse.c
  src/integrate/nvector_ops.c
  src/output/writer.c
  src/output/shortest.cc
  src/simulate.c
  src/auto_dt.c
  src/run.c
  src/workprec.c
  src/convergence.c
  src/tribreak.c
  src/output/module.c
  src/output/plot_load.c
  src/output/netcdf.c
  src/output/checkpoint.c
  src/output/json.c
  src/output/manifest.c
  src/sweep/sweep.c)
if(MPI_C_FOUND)
  target_compile_definitions(segcrush_core PUBLIC SC_HAVE_MPI=1)
  message(STATUS "segcrush: MPI found (${MPI_C_LIB_NAMES}): segcrush sweep deals members to MPI ranks (segcrush_mpi.so)")
else()
  message(STATUS "segcrush: MPI not found: segcrush sweep runs on one machine only")
endif()
target_include_directories(segcrush_core
  PUBLIC ${CMAKE_SOURCE_DIR}/include
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(segcrush_core PUBLIC _POSIX_C_SOURCE=200809L)
# The inner loops of the physics terms, the operator and the vector operations
# run over species (n = 2..16) or cells: gcc's -O2 vectoriser (the
# "very cheap" cost model) declines loops whose trip count is not known, and
# the dynamic model takes them. Vectorising does not reorder floating-point
# sums without -ffast-math, so results keep their bits (docs/performance.md).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/physics/segregation.c src/physics/pressure.c src/physics/diffusion.c
    src/numerics/kt.c src/numerics/fdjac.c src/numerics/hqr.c src/integrate/nvector_ops.c src/integrate/sparse.c
    PROPERTIES COMPILE_OPTIONS "-fvect-cost-model=dynamic")
endif()
# the last place the module loader looks: this build tree (tests, benchmarks and fuzzers live below it)
set_property(SOURCE src/output/module.c APPEND PROPERTY COMPILE_DEFINITIONS SC_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(segcrush_core ${SC_MODULES}) # whatever links the core can load them
set_source_files_properties(src/output/shortest.cc PROPERTIES COMPILE_OPTIONS "-fno-exceptions;-fno-rtti")
# libstdc++'s to_chars goes into each binary, so no run loads libstdc++.so for it.
# Not under the sanitizers: ASan intercepts __cxa_throw and must find the real
# one at start-up, which a static copy does not export, and muparser (the
# expression module) throws and catches its parse errors inside libstdc++.so.
if(NOT (SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ))
  target_link_options(segcrush_core INTERFACE -static-libstdc++)
endif()
target_link_libraries(segcrush_core
  PUBLIC SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial
         PkgConfig::YAML PkgConfig::ZLIB PkgConfig::JANSSON ${CMAKE_DL_LIBS} m)

add_executable(segcrush src/cli/main.c src/cli/sweep_cmd.c src/cli/signals.c)
target_include_directories(segcrush PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(segcrush PRIVATE segcrush_core)

enable_testing()
add_subdirectory(tests)
if(SEGCRUSH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(bench)
