# libFuzzer targets (configure with -DSLEW_FUZZ=ON and clang; see the
# README's "Fuzzing"). The library, and everything else in this build, is
# compiled with coverage instrumentation, AddressSanitizer and clang's
# UBSan (float-cast-overflow included), any report fatal; the targets are
# linked with libFuzzer's main.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SLEW_FUZZ needs clang (-DCMAKE_C_COMPILER=clang)")
endif()

set(SLEW_FUZZ_SANITIZE -fsanitize=address,undefined,float-cast-overflow
    -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
foreach(lib slew slew_io)
  target_compile_options(${lib}_objects PRIVATE -fsanitize=fuzzer-no-link ${SLEW_FUZZ_SANITIZE})
  # Whatever links the libraries (tests, CLI, benchmarks) needs the runtimes.
  target_link_options(${lib} PUBLIC -fsanitize=address,undefined)
  target_link_options(${lib}_static INTERFACE -fsanitize=address,undefined)
endforeach()

# Shared by the library targets: the pipeline and its checks.
add_library(slew_fuzz_pipeline STATIC pipeline.c)
target_compile_options(slew_fuzz_pipeline PRIVATE -fsanitize=fuzzer-no-link ${SLEW_FUZZ_SANITIZE})
target_link_libraries(slew_fuzz_pipeline PUBLIC slew_io_static)

foreach(name fuzz_system fuzz_params)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${SLEW_FUZZ_SANITIZE})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${SLEW_FUZZ_SANITIZE})
  target_link_libraries(${name} PRIVATE slew_fuzz_pipeline)
endforeach()

# The CLI: every file of cli/ but the one holding main(); cli_size wrapped
# (fuzz_cli.c says why).
set(SLEW_FUZZ_CLI_SOURCES ${SLEW_CLI_SOURCES})
list(REMOVE_ITEM SLEW_FUZZ_CLI_SOURCES cli/entry.c)
list(TRANSFORM SLEW_FUZZ_CLI_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
add_executable(fuzz_cli fuzz_cli.c ${SLEW_FUZZ_CLI_SOURCES})
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli)
target_compile_definitions(fuzz_cli PRIVATE
  SLEW_FUZZ_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
target_compile_options(fuzz_cli PRIVATE -fsanitize=fuzzer ${SLEW_FUZZ_SANITIZE})
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer ${SLEW_FUZZ_SANITIZE}
  -Wl,--wrap=cli_size)
target_link_libraries(fuzz_cli PRIVATE slew_io_static PkgConfig::JANSSON)
