cmake_minimum_required(VERSION 3.22)
project(catchsim VERSION 0.1.0 LANGUAGES CXX)

option(CATCHSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CATCHSIM_BUILD_BENCHMARKS "Build the Google Benchmark binary" ON)
option(CATCHSIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CATCHSIM_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang; the asan preset does)" OFF)
set(CATCHSIM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/CatchsimOptions.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's Bullet CMake config is broken; pkg-config gives the double-precision libraries together
# with the matching -DBT_USE_DOUBLE_PRECISION, which must never be mixed with the float ones.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_subdirectory(robot)
add_subdirectory(planners)
add_subdirectory(replays)
add_subdirectory(engine)
add_subdirectory(tools)

if(CATCHSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CATCHSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(CATCHSIM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
