cmake_minimum_required(VERSION 3.18)
project(asiswalk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASISWALK_BUILD_TESTS "Build the C++ unit tests (ctest)" ON)
option(ASISWALK_BUILD_PYTHON "Build the pybind11 module asiswalk._native" ON)
option(ASISWALK_BUILD_BENCH "Build the benchmarks (PCL peer when found)" OFF)
option(ASISWALK_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Where the Python module lands: by default inside the add-on package, so that
# `addon/` on sys.path (or the add-on folder in Blender) finds it.
set(ASISWALK_NATIVE_OUTPUT_DIR "${CMAKE_CURRENT_SOURCE_DIR}/addon/asiswalk"
    CACHE PATH "Directory that receives the _native extension module")

if(ASISWALK_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(native)
if(ASISWALK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
