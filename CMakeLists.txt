cmake_minimum_required(VERSION 3.20)
project(slew VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")

option(SLEW_WERROR "Treat warnings as errors" OFF)
option(SLEW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SLEW_FUZZ "Build the libFuzzer targets of fuzz/ (clang)" OFF)

add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wformat=2)
if(SLEW_WERROR)
  add_compile_options(-Werror)
endif()
if(SLEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke lapack blas)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
# SLICOT (Fortran, no pkg-config file): MB05OD, the matrix exponential.
find_library(SLICOT_LIBRARY slicot REQUIRED)

# The library: numerics in src/, file formats in src/io/. New modules are
# picked up by the glob so that parallel work does not fight over this file.
file(GLOB SLEW_SOURCES CONFIGURE_DEPENDS src/*.c src/io/*.c)
add_library(slew STATIC ${SLEW_SOURCES})
target_include_directories(slew PUBLIC include PRIVATE src)
target_link_libraries(slew PUBLIC PkgConfig::LAPACKE PkgConfig::INIH PkgConfig::MATIO ${SLICOT_LIBRARY} m)

# The command-line program: a thin client of include/slew.h.
file(GLOB SLEW_CLI_SOURCES CONFIGURE_DEPENDS cli/*.c)
add_executable(slew_cli ${SLEW_CLI_SOURCES})
set_target_properties(slew_cli PROPERTIES OUTPUT_NAME slew)
target_link_libraries(slew_cli PRIVATE slew PkgConfig::JANSSON)

# Benchmarks (run by `make bench`, never by the tests).
file(GLOB SLEW_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.c)
foreach(src ${SLEW_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE src)
  target_link_libraries(${name} PRIVATE slew)
endforeach()

enable_testing()
find_program(PYTHON3 NAMES python3 REQUIRED)

# Unit tests: one cmocka executable per tests/unit/test_*.c, run from
# tests/ so that reference data is found at ref/.
file(GLOB SLEW_UNIT_TESTS CONFIGURE_DEPENDS tests/unit/test_*.c)
foreach(src ${SLEW_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE src tests/unit)
  target_link_libraries(${name} PRIVATE slew PkgConfig::CMOCKA PkgConfig::JANSSON)
  add_test(NAME unit.${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests)
endforeach()

# End-to-end tests of the CLI: Python scripts that run the binary and compare
# numbers (never text) against the committed references.
file(GLOB SLEW_E2E_TESTS CONFIGURE_DEPENDS tests/e2e/test_*.py)
foreach(src ${SLEW_E2E_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME e2e.${name}
           COMMAND ${PYTHON3} ${src} $<TARGET_FILE:slew_cli>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests)
  set_tests_properties(e2e.${name} PROPERTIES
    ENVIRONMENT "SLEW_BUILD_DIR=${CMAKE_BINARY_DIR};SLEW_SANITIZE=$<BOOL:${SLEW_SANITIZE}>")
endforeach()

if(SLEW_FUZZ)
  add_subdirectory(fuzz)
endif()
