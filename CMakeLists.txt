cmake_minimum_required(VERSION 3.20)

# The version is defined once, as SLEW_VERSION in the public header.
file(STRINGS include/slew.h slew_version_line REGEX "^#define SLEW_VERSION ")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" slew_version "${slew_version_line}")
project(slew VERSION ${slew_version} LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")

option(SLEW_WERROR "Treat warnings as errors" OFF)
option(SLEW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# Only the libraries are needed when slew is a subproject (add_subdirectory):
# the program, the tests (cmocka, jansson, python3, mpmath) and the
# benchmarks default to ON at top level only.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" slew_top_level)
option(SLEW_BUILD_CLI "Build the slew command-line program (needs jansson)" ${slew_top_level})
option(SLEW_BUILD_TESTS "Build the tests (needs cmocka, jansson, python3)" ${slew_top_level})
option(SLEW_BUILD_BENCH "Build the benchmark programs of bench/" ${slew_top_level})
option(SLEW_FUZZ "Build the libFuzzer targets of fuzz/ (clang)" OFF)

add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wformat=2)
# Always an error: a call to an undeclared function compiles under some
# compilers and fails only at link time (clang without CMPLX from numcheck.h).
add_compile_options(-Werror=implicit-function-declaration)
if(SLEW_WERROR)
  add_compile_options(-Werror)
endif()
if(SLEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(${PROJECT_SOURCE_DIR}/cmake/slewDependencies.cmake)
slew_find_dependencies(slew_dependencies_found slew_dependencies_missing)
if(NOT slew_dependencies_found)
  message(FATAL_ERROR "slew: not found: ${slew_dependencies_missing} (make deps installs them)")
endif()

# ---------------------------------------------------------------------------
# The libraries. Explicit lists, one file per line.

# The public headers, installed as they are.
set(SLEW_PUBLIC_HEADERS
  include/slew.h
  include/slew_io.h
  include/slew_analysis.h
  include/slew_sweep.h
  include/slew_fit.h
  include/slew_nlsim.h
  include/slew_bench.h
)

# libslew: the numerics (slew.h); links LAPACKE, OpenBLAS, SLICOT and libm only.
set(SLEW_CORE_SOURCES
  src/blas.c
  src/compare.c
  src/eigen.c
  src/eigen_payload.c
  src/exact.c
  src/exact_response.c
  src/exact_rig.c
  src/freqresp.c
  src/models.c
  src/modes.c
  src/nlsim.c
  src/numcheck.c
  src/poles.c
  src/profile.c
  src/sim.c
  src/spin.c
  src/status.c
  src/system.c
  src/analysis/bench.c
  src/analysis/cost.c
  src/analysis/fit.c
  src/analysis/exact_time.c
  src/analysis/freq.c
  src/analysis/locus.c
  src/analysis/map.c
  src/analysis/metrics.c
  src/analysis/modes.c
  src/analysis/nlsim.c
  src/analysis/plausibility.c
  src/analysis/paper.c
  src/analysis/poles.c
  src/analysis/report.c
  src/analysis/report_compute.c
  src/analysis/settings.c
  src/analysis/shape.c
  src/analysis/sweep.c
  src/analysis/time.c
  src/analysis/verdict.c
)

# libslew_io: the file formats (slew_io.h); links libslew, inih, matio.
set(SLEW_IO_SOURCES
  src/io/figure.c
  src/io/fit_files.c
  src/io/write_bench.c
  src/io/ini.c
  src/io/mat.c
  src/io/number.c
  src/io/outdir.c
  src/io/outfile.c
  src/io/sweep_files.c
  src/io/write_compare.c
  src/io/write_freqresp.c
  src/io/write_friction_map.c
  src/io/write_info.c
  src/io/write_json.c
  src/io/write_locus.c
  src/io/write_model.c
  src/io/write_modes.c
  src/io/write_paper.c
  src/io/write_plot.c
  src/io/write_poles.c
  src/io/write_report.c
  src/io/write_report_data.c
  src/io/write_shape.c
  src/io/write_sweep.c
  src/io/write_time.c
)

# The ABI may change at every 0.x release, so the soname carries
# major.minor until 1.0 (libslew.so.0.1), then the major version alone.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(SLEW_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(SLEW_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

# slew_add_library(<name> SOURCES <files> [USES <slew library>] LINKS <deps>):
# one set of position-independent objects linked twice, into the shared
# lib<name>.so (target <name>; exports only slew_*, see cmake/slew.map) and
# the static lib<name>.a (target <name>_static). USES names the slew library
# this one is built on (its shared or static flavour to match); LINKS are
# private dependencies (recorded as link-only for the static flavour).
function(slew_add_library name)
  cmake_parse_arguments(arg "" "USES" "SOURCES;LINKS" ${ARGN})
  add_library(${name}_objects OBJECT ${arg_SOURCES})
  set_target_properties(${name}_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name}_objects PRIVATE include src src/analysis src/io)
  target_link_libraries(${name}_objects PRIVATE ${arg_LINKS})

  add_library(${name} SHARED $<TARGET_OBJECTS:${name}_objects>)
  set_target_properties(${name} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${SLEW_SOVERSION}
    LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/slew.map)
  target_link_options(${name} PRIVATE
    "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/slew.map"
    "LINKER:--no-undefined")

  add_library(${name}_static STATIC $<TARGET_OBJECTS:${name}_objects>)
  set_target_properties(${name}_static PROPERTIES OUTPUT_NAME ${name})

  foreach(target ${name} ${name}_static)
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PRIVATE ${arg_LINKS})
    # The name an installed package gives it, also usable in this build.
    add_library(slew::${target} ALIAS ${target})
  endforeach()
  if(arg_USES)
    target_link_libraries(${name} PUBLIC ${arg_USES})
    target_link_libraries(${name}_static PUBLIC ${arg_USES}_static)
  endif()
endfunction()

slew_add_library(slew SOURCES ${SLEW_CORE_SOURCES}
  LINKS PkgConfig::SLEW_CORE_DEPS slew_deps::slicot
        slew_deps::sundials_cvode slew_deps::sundials_nvecserial
        OpenMP::OpenMP_C m)
# src/blas.c's constructor (OpenBLAS on one thread by default) is referenced
# by nothing, so a static link must ask for it; slew.pc says the same.
set(SLEW_STATIC_LINK_OPTION "-Wl,--undefined=slew_blas_threads_default_")
target_link_options(slew_static INTERFACE ${SLEW_STATIC_LINK_OPTION})
slew_add_library(slew_io SOURCES ${SLEW_IO_SOURCES} USES slew
  LINKS PkgConfig::SLEW_IO_DEPS m)

# ---------------------------------------------------------------------------
# The command-line program: a thin client of slew.h and slew_io.h, linked
# statically so that it runs from the build tree and needs no rpath.
if(SLEW_BUILD_CLI OR SLEW_BUILD_TESTS)
  pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
endif()

if(SLEW_BUILD_CLI)
  set(SLEW_CLI_SOURCES
    cli/cmd_bench.c
    cli/cmd_bode.c
    cli/cmd_compare.c
    cli/cmd_eigen.c
    cli/cmd_fit.c
    cli/cmd_info.c
    cli/cmd_locus.c
    cli/cmd_model.c
    cli/cmd_modes.c
    cli/cmd_poles.c
    cli/cmd_report.c
    cli/cmd_shape.c
    cli/report_figures.c
    cli/cmd_slope.c
    cli/cmd_step.c
    cli/cmd_sim.c
    cli/cmd_friction_map.c
    cli/cmd_sweep.c
    cli/cmd_table2.c
    cli/common.c
    cli/entry.c
    cli/main.c
    cli/output.c
  )
  add_executable(slew_cli ${SLEW_CLI_SOURCES})
  set_target_properties(slew_cli PROPERTIES OUTPUT_NAME slew)
  target_link_libraries(slew_cli PRIVATE slew_io_static)
  install(TARGETS slew_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Benchmarks (run by `make bench`, never by the tests). The workloads of
# `slew bench eigen|step|locus|sim` are in the library (slew_bench.h, one
# implementation, unit-tested); bench/ holds those without a subcommand.
if(SLEW_BUILD_BENCH)
  set(SLEW_BENCH_SOURCES
    bench/bench_roots.c
    bench/bench_exact.c
    bench/bench_modes.c
  )
  foreach(src ${SLEW_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE src)
    target_link_libraries(${name} PRIVATE slew_static)
  endforeach()
endif()

# Fuzzers (clang, -DSLEW_FUZZ=ON): fuzz/CMakeLists.txt.
if(SLEW_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------------------
# Installation: headers, both flavours of both libraries, pkg-config files
# and a relocatable CMake package (find_package(slew), targets slew::*).
include(CMakePackageConfigHelpers)
set(SLEW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/slew)
set(SLEW_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(FILES ${SLEW_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS slew slew_static slew_io slew_io_static EXPORT slewTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT slewTargets NAMESPACE slew:: DESTINATION ${SLEW_CMAKE_DIR})
configure_package_config_file(cmake/slewConfig.cmake.in
  ${PROJECT_BINARY_DIR}/slewConfig.cmake INSTALL_DESTINATION ${SLEW_CMAKE_DIR})
# 0.x: a different minor version is a different ABI (see SLEW_SOVERSION).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/slewConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/slewConfig.cmake
              ${PROJECT_BINARY_DIR}/slewConfigVersion.cmake
              cmake/slewDependencies.cmake
        DESTINATION ${SLEW_CMAKE_DIR})

# The .pc files locate the prefix from their own directory (${pcfiledir}),
# so that the installed tree can be moved (and staged by the tests).
file(RELATIVE_PATH SLEW_PC_PREFIX_FROM_PCDIR
     /prefix/${SLEW_PKGCONFIG_DIR} /prefix)
string(REGEX REPLACE "/$" "" SLEW_PC_PREFIX_FROM_PCDIR "${SLEW_PC_PREFIX_FROM_PCDIR}")
foreach(dir LIBDIR INCLUDEDIR)  # an absolute directory stays as given
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(SLEW_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(SLEW_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
list(JOIN SLEW_CORE_PKG_MODULES " " SLEW_CORE_PC_REQUIRES)
list(JOIN SLEW_IO_PKG_MODULES " " SLEW_IO_PC_REQUIRES)
foreach(pc slew slew_io)
  configure_file(cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${SLEW_PKGCONFIG_DIR})
endforeach()

# ---------------------------------------------------------------------------
# Tests.
if(SLEW_BUILD_TESTS)
  enable_testing()
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
  find_program(PYTHON3 NAMES python3 REQUIRED)

  # Unit tests: one cmocka executable per file, run from tests/ so that
  # reference data is found at ref/. They link the static libraries (and
  # the libraries' own dependencies, whose headers some of them use).
  set(SLEW_UNIT_TESTS
    tests/unit/test_analysis.c
    tests/unit/test_analysis_report.c
    tests/unit/test_blas.c
    tests/unit/test_compare.c
    tests/unit/test_eigen.c
    tests/unit/test_eigen_payload.c
    tests/unit/test_eigen_random.c
    tests/unit/test_exact.c
    tests/unit/test_exact_rig.c
    tests/unit/test_fit.c
    tests/unit/test_fit_curves.c
    tests/unit/test_exact_time.c
    tests/unit/test_figure.c
    tests/unit/test_ini.c
    tests/unit/test_ini_parse.c
    tests/unit/test_info.c
    tests/unit/test_bad_numbers.c
    tests/unit/test_bench.c
    tests/unit/test_locus.c
    tests/unit/test_metrics.c
    tests/unit/test_models.c
    tests/unit/test_models_rig.c
    tests/unit/test_nlsim.c
    tests/unit/test_modes.c
    tests/unit/test_number.c
    tests/unit/test_numcheck.c
    tests/unit/test_outfile.c
    tests/unit/test_poles.c
    tests/unit/test_profile.c
    tests/unit/test_report_compute.c
    tests/unit/test_shape.c
    tests/unit/test_sim.c
    tests/unit/test_spin.c
    tests/unit/test_status.c
    tests/unit/test_sweep.c
    tests/unit/test_sweep_spec.c
    tests/unit/test_system.c
    tests/unit/test_time_warnings.c
    tests/unit/test_voltage_plant.c
  )
  foreach(src ${SLEW_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE src tests/unit)
    target_link_libraries(${name} PRIVATE slew_io_static PkgConfig::SLEW_CORE_DEPS
                          PkgConfig::SLEW_IO_DEPS PkgConfig::CMOCKA PkgConfig::JANSSON)
    add_test(NAME unit.${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests)
  endforeach()

  # End-to-end tests of the CLI: Python scripts that run the binary and
  # compare numbers (never text) against the committed references.
  if(SLEW_BUILD_CLI)
    set(SLEW_E2E_TESTS
      tests/e2e/test_bad_numbers.py
      tests/e2e/test_cli_general.py
      tests/e2e/test_cli_limits.py
      tests/e2e/test_eigen_cli.py
      tests/e2e/test_eigen_payload_cli.py
      tests/e2e/test_exact_cli.py
      tests/e2e/test_fit_cli.py
      tests/e2e/test_exact_time_cli.py
      tests/e2e/test_mat_octave.py
      tests/e2e/test_info_cli.py
      tests/e2e/test_models_cli.py
      tests/e2e/test_output_safety.py
      tests/e2e/test_output_format.py
      tests/e2e/test_report.py
      tests/e2e/test_locus_cli.py
      tests/e2e/test_rig_models_cli.py
      tests/e2e/test_spin_cli.py
      tests/e2e/test_step_cli.py
      tests/e2e/test_sim_cli.py
      tests/e2e/test_sweep_cli.py
    )
    foreach(src ${SLEW_E2E_TESTS})
      get_filename_component(name ${src} NAME_WE)
      add_test(NAME e2e.${name}
               COMMAND ${PYTHON3} ${PROJECT_SOURCE_DIR}/${src} $<TARGET_FILE:slew_cli>
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests)
      set_tests_properties(e2e.${name} PROPERTIES
        ENVIRONMENT "SLEW_BUILD_DIR=${PROJECT_BINARY_DIR};SLEW_SANITIZE=$<BOOL:${SLEW_SANITIZE}>")
    endforeach()
  endif()

  # The installed package: `cmake --install` into <build>/stage, then the
  # programs of examples/c built against it with pkg-config (shared and
  # static) and with find_package, run and checked against tests/ref.
  # Not under the sanitizers: the examples are plain programs, and a
  # sanitized library cannot be linked into them.
  if(NOT SLEW_SANITIZE)
    add_test(NAME install.examples
             COMMAND ${PYTHON3} ${PROJECT_SOURCE_DIR}/tests/install/test_installed.py
                     --build ${PROJECT_BINARY_DIR} --stage ${PROJECT_BINARY_DIR}/stage
                     --libdir ${CMAKE_INSTALL_LIBDIR} --cc ${CMAKE_C_COMPILER}
                     --cmake ${CMAKE_COMMAND}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests)
  endif()
endif()
