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

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Torch REQUIRED)
if(RARL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(src)

if(RARL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RARL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
