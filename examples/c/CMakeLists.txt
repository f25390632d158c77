# Builds the two examples against an installed slew, found by find_package.
# slew installed under a prefix CMake does not search:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=$HOME/.local && cmake --build build
# -DSLEW_EXAMPLES_STATIC=ON links the static libraries instead.
cmake_minimum_required(VERSION 3.20)
project(slew_examples LANGUAGES C)

find_package(slew 0.1 REQUIRED)

option(SLEW_EXAMPLES_STATIC "Link libslew.a and libslew_io.a" OFF)
if(SLEW_EXAMPLES_STATIC)
  set(suffix _static)
endif()

# The numerics only: libslew.
add_executable(beam_modes beam_modes.c)
target_link_libraries(beam_modes PRIVATE slew::slew${suffix})

# Reads a system file: libslew_io, which brings libslew.
add_executable(step_response step_response.c)
target_link_libraries(step_response PRIVATE slew::slew_io${suffix})
