cmake_minimum_required(VERSION 3.25)
project(rarl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(RARL_BUILD_TESTS "Build the tests" ON)
option(RARL_BUILD_BENCH "Build the benchmarks" ON)
option(RARL_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(RARL_BUILD_PYTHON "Build the Python module (pybind11)" ON)

# The libraries also go into the Python extension, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Debian's python3, which has python3-numpy, unless told otherwise (-DPython3_EXECUTABLE=...).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(Torch REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(GIF REQUIRED)
if(RARL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# The learner plugin (src/rl/learner.hpp) is found through each program's run path.
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

add_subdirectory(src)
if(RARL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(RARL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RARL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RARL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
