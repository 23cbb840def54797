cmake_minimum_required(VERSION 3.18)
# One version for the project, the library's SONAME, segcrush --version and
# the installed package files: SC_VERSION in the public header.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/segcrush/segcrush.h SC_VERSION_LINE REGEX "^#define SC_VERSION \"")
string(REGEX REPLACE "^#define SC_VERSION \"([0-9.]+)\".*" "\\1" SC_VERSION_NUMBER "${SC_VERSION_LINE}")
project(segcrush VERSION ${SC_VERSION_NUMBER} LANGUAGES C CXX)
include(GNUInstallDirs)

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
# No fused multiply-adds: the same sums round the same on every target
# (gcc's -std=c11 already forbids them, clang's default would fuse within an
# expression wherever the target has FMA), which the vectorised products of
# B (src/physics/bmatrix.h) rely on to keep the bits of row-by-row sums.
add_compile_options(-ffp-contract=off)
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
pkg_check_modules(GD REQUIRED IMPORTED_TARGET gdlib) # libgd (BSD-style licence): the animated GIF of plot --frames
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
set_target_properties(segcrush_common PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(segcrush_common PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(segcrush_common PRIVATE _POSIX_C_SOURCE=200809L)

# The modules (src/output/module.h): NetCDF (with HDF5 and what libnetcdf
# brings: curl, GnuTLS, Kerberos, LDAP, ICU) and PLplot are loaded only by a
# run that writes run.nc or a checkpoint, reads one, or draws, so neither
# the core nor the executables link them. They are built beside segcrush,
# where the loader looks for them; only their table is exported.
add_library(segcrush_netcdf MODULE src/output/netcdf_run.c src/output/netcdf_checkpoint.c)
target_link_libraries(segcrush_netcdf PRIVATE PkgConfig::NETCDF PkgConfig::ZLIB) # zlib: the checkpoint's CRC-32
add_library(segcrush_plot MODULE src/output/plot.c src/output/fitplot.c src/output/lines.c src/output/plot_module.c src/output/gif.c
                                 $<TARGET_OBJECTS:segcrush_common>)
target_link_libraries(segcrush_plot PRIVATE PkgConfig::PLPLOT PkgConfig::GD m)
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
  add_library(segcrush_fitmpi MODULE src/fit/fit_mpi.c) # segcrush fit's runs dealt to the ranks (src/fit/fit_mpi_module.h)
  target_link_libraries(segcrush_fitmpi PRIVATE MPI::MPI_C)
  list(APPEND SC_MODULES segcrush_fitmpi)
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
  src/scene/read_observe.c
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
  src/numerics/dominant.c
  src/numerics/kt.c
  src/numerics/fdjac.c
  src/integrate/integrator.c
  src/integrate/cvode_bdf.c
  src/integrate/sparse.c
  src/integrate/newton_sum.c
  src/integrate/nvector_ops.c
  src/output/writer.c
  src/output/shortest.cc
  src/simulate.c
  src/timeloop/setup.c
  src/timeloop/stepper.c
  src/timeloop/events.c
  src/timeloop/monitors.c
  src/timeloop/checkpoints.c
  src/timeloop/observables.c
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
  src/sweep/sweep.c
  src/fit/fit.c
  src/api.c
  src/system.c)
# The same objects make libsegcrush.so (below): position-independent, and
# nothing visible outside the library but what segcrush.h marks SC_API.
set_target_properties(segcrush_core PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden
                                               CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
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
    src/numerics/kt.c src/numerics/fdjac.c src/numerics/hqr.c src/numerics/dominant.c src/integrate/nvector_ops.c src/integrate/sparse.c src/integrate/newton_sum.c
    PROPERTIES COMPILE_OPTIONS "-fvect-cost-model=dynamic")
  # The field bound's square roots of the fractions (clamped at 0, so no
  # domain error) vectorise only when sqrt need not set errno; sqrt is
  # correctly rounded either way, so the bits stay (docs/performance.md).
  set_property(SOURCE src/physics/segregation.c APPEND PROPERTY COMPILE_OPTIONS "-fno-math-errno")
endif()
# the last place the module loader looks: this build tree (tests, benchmarks and fuzzers live below it)
set_property(SOURCE src/output/module.c APPEND PROPERTY COMPILE_DEFINITIONS SC_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}")
# installed, the modules are in LIBDIR/segcrush: beside libsegcrush.so's
# directory for programs that load it, this far from the executable for segcrush
set(SC_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/segcrush)
file(RELATIVE_PATH SC_MODULE_FROM_BINDIR /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${SC_MODULE_INSTALL_DIR})
set_property(SOURCE src/output/module.c APPEND PROPERTY COMPILE_DEFINITIONS SC_MODULE_FROM_BINDIR="${SC_MODULE_FROM_BINDIR}")
add_dependencies(segcrush_core ${SC_MODULES}) # whatever links the core can load them
set_source_files_properties(src/output/shortest.cc PROPERTIES COMPILE_OPTIONS "-fno-exceptions;-fno-rtti")
# libstdc++'s to_chars goes into each binary, so no run loads libstdc++.so for it.
# Not under the sanitizers: ASan intercepts __cxa_throw and must find the real
# one at start-up, which a static copy does not export, and muparser (the
# expression module) throws and catches its parse errors inside libstdc++.so.
if(NOT (SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ))
  target_link_options(segcrush_core INTERFACE -static-libstdc++)
endif()
# segcrush fit (src/fit/): MINPACK's Levenberg-Marquardt from cminpack
# (BSD-3-Clause, like the project)
pkg_check_modules(CMINPACK REQUIRED IMPORTED_TARGET cminpack)
target_link_libraries(segcrush_core
  PUBLIC SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial
         PkgConfig::YAML PkgConfig::ZLIB PkgConfig::JANSSON PkgConfig::CMINPACK ${CMAKE_DL_LIBS} m)

# libsegcrush.so: the public API of include/segcrush/segcrush.h. Before 1.0
# a minor release may change the ABI, so the SONAME carries major.minor.
# The static libstdc++ (shortest.cc) and everything else linked in stay
# hidden (--exclude-libs).
add_library(segcrush_shared SHARED $<TARGET_OBJECTS:segcrush_core> $<TARGET_OBJECTS:segcrush_common>)
set_target_properties(segcrush_shared PROPERTIES OUTPUT_NAME segcrush EXPORT_NAME segcrush
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LINKER_LANGUAGE CXX)
target_include_directories(segcrush_shared INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_options(segcrush_shared PRIVATE -static-libstdc++ -Wl,--exclude-libs,ALL)
if(NOT (SEGCRUSH_SANITIZE OR SEGCRUSH_FUZZ))
  target_link_options(segcrush_shared PRIVATE -Wl,--no-undefined)
endif()
target_link_libraries(segcrush_shared
  PRIVATE SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse SUNDIALS::nvecserial
          PkgConfig::YAML PkgConfig::ZLIB PkgConfig::JANSSON PkgConfig::CMINPACK ${CMAKE_DL_LIBS} m)
add_dependencies(segcrush_shared ${SC_MODULES})

# The command line links the static core: it calls the core's internal
# functions (pictures, manifests, sweeps by member), which the shared
# library does not export, and it runs without a library search path.
add_executable(segcrush src/cli/main.c src/cli/sweep_cmd.c src/cli/fit_cmd.c src/cli/batch_args.c src/cli/signals.c src/cli/heap.c)
target_include_directories(segcrush PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(segcrush PRIVATE segcrush_core)

# The Python module (src/python/segcrush: ctypes over libsegcrush.so) into
# build/python, where PYTHONPATH=build/python finds it beside the library.
add_custom_target(segcrush_python ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/src/python/segcrush ${CMAKE_BINARY_DIR}/python/segcrush
  COMMENT "segcrush: the Python module into build/python")
add_dependencies(segcrush_python segcrush_shared)

# ---- cmake --install build --prefix P ----
# P/bin/segcrush; P/LIBDIR/libsegcrush.so* with the modules in
# P/LIBDIR/segcrush (where both the command line and the library look,
# src/output/module.c); the header; pkg-config and CMake package files;
# the docs; the Python module where Debian's python3 looks under P.
include(CMakePackageConfigHelpers)
set(SC_PYTHON_VERSION 3)
execute_process(COMMAND /usr/bin/python3 -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE SC_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(SEGCRUSH_PYTHON_INSTALL_DIR lib/python${SC_PYTHON_VERSION}/dist-packages
    CACHE STRING "where under the prefix the Python module is installed")
# the installed module finds libsegcrush.so this far from its own directory
file(RELATIVE_PATH SC_LIBDIR_FROM_PYTHON /prefix/${SEGCRUSH_PYTHON_INSTALL_DIR}/segcrush /prefix/${CMAKE_INSTALL_LIBDIR})
file(WRITE ${CMAKE_BINARY_DIR}/package/_installed.py
  "# written by cmake: where the installed module finds libsegcrush.so, from its own directory\n"
  "LIBRARY_DIR = \"${SC_LIBDIR_FROM_PYTHON}\"\n")
install(TARGETS segcrush RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS segcrush_shared EXPORT segcrushTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${SC_MODULES} LIBRARY DESTINATION ${SC_MODULE_INSTALL_DIR})
install(FILES include/segcrush/segcrush.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/segcrush)
file(RELATIVE_PATH SC_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(src/package/segcrush.pc.in ${CMAKE_BINARY_DIR}/package/segcrush.pc @ONLY)
configure_file(src/package/segcrushConfig.cmake.in ${CMAKE_BINARY_DIR}/package/segcrushConfig.cmake @ONLY)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/segcrushConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/segcrush.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT segcrushTargets NAMESPACE segcrush:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/segcrush)
install(FILES ${CMAKE_BINARY_DIR}/package/segcrushConfig.cmake ${CMAKE_BINARY_DIR}/package/segcrushConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/segcrush)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE CHANGELOG.md CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY src/python/segcrush DESTINATION ${SEGCRUSH_PYTHON_INSTALL_DIR}
        PATTERN __pycache__ EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/package/_installed.py DESTINATION ${SEGCRUSH_PYTHON_INSTALL_DIR}/segcrush)

enable_testing()
add_subdirectory(tests)
if(SEGCRUSH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(bench)
