cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK config needs MPI's C target (see docs/qt6-vtk notes).
project(Pickline VERSION 0.1.0 LANGUAGES C CXX)

option(PICKLINE_BUILD_TESTS "Build the GoogleTest / Qt Test suites" ON)
option(PICKLINE_BUILD_BENCHMARK "Build the Google Benchmark programs" ON)
option(PICKLINE_BUILD_GUI "Build widgets/ and the Qt GUI (needs Qt 6, VTK 9); OFF builds core + CLI without Qt" ON)
option(PICKLINE_BUILD_FUZZ "Build the libFuzzer harnesses of the link codecs (clang; scripts/fuzz.sh)" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings live on an INTERFACE target that every project target links PRIVATE: no global flags.
add_library(pickline_warnings INTERFACE)
target_compile_options(pickline_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
add_library(pickline::warnings ALIAS pickline_warnings)

# Sanitizers (scripts/test.sh builds build-asan with address,undefined): on the same INTERFACE
# target, so every project target is instrumented and linked with the runtime, and nothing else is.
set(PICKLINE_SANITIZE "" CACHE STRING "Sanitizers for every project target, e.g. address,undefined (empty: none)")
if(PICKLINE_SANITIZE)
  target_compile_options(pickline_warnings INTERFACE -fsanitize=${PICKLINE_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(pickline_warnings INTERFACE -fsanitize=${PICKLINE_SANITIZE})
endif()

add_subdirectory(core)
if(PICKLINE_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(PICKLINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PICKLINE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
