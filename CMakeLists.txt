cmake_minimum_required(VERSION 3.18)
project(bridgenav VERSION 0.1.0 LANGUAGES CXX)

# Release by default: navigation code is numerically heavy and the benchmarks
# and statistical tests are calibrated for optimised builds.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BRIDGENAV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BRIDGENAV_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(BRIDGENAV_WERROR "Treat warnings as errors" OFF)
# Unity build of the libraries and the CLI (not of the tests): each folder's
# sources compile as a few large translation units, so Eigen's and Ceres'
# templates are instantiated and optimised once per batch, not once per file.
# With clang-14 on two cores the CLI builds in about half the time
# (README, "Building", has the measurement); the binary's outputs are unchanged.
option(BRIDGENAV_UNITY_BUILD "Unity-build the libraries and the CLI" ON)
set(BRIDGENAV_UNITY_BATCH_SIZE 16 CACHE STRING "Source files per unity translation unit")
# libFuzzer targets of every parser (fuzz/, docs/reliability.md): needs clang;
# core and sim are built with ASan + UBSan, nothing else is built.
option(BRIDGENAV_FUZZ "Build only the libFuzzer targets (clang, ASan, UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-deprecated-declarations)
if(BRIDGENAV_WERROR)
  add_compile_options(-Werror)
endif()
if(BRIDGENAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BRIDGENAV_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14 (scripts/fuzz.sh does)")
  endif()
  set(BRIDGENAV_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_options(-fsanitize=fuzzer-no-link ${BRIDGENAV_SANITIZERS} -fno-omit-frame-pointer -g)
  add_link_options(${BRIDGENAV_SANITIZERS})
  set(BRIDGENAV_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(BRIDGENAV_BUILD_BENCH OFF CACHE BOOL "" FORCE)
endif()

# Every dependency is a Debian 12 package installed by scripts/setup.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
find_package(ZLIB REQUIRED)

# Where the real datasets live (read-only, never copied into the repository).
set(BRIDGENAV_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data"
    CACHE PATH "Directory with the shared real datasets (optional)")

include(cmake/bridgenav_helpers.cmake)

enable_testing()
if(BRIDGENAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# One target per top-level folder; dependencies are one-way:
# core <- identification, filters, evaluation, factors <- estimation <- apps;
# sim, identification, filters, evaluation <- compare <- apps;
# identification, filters, evaluation <- report <- apps.
set(BRIDGENAV_DIRS core sim identification filters evaluation compare factors estimation report
    apps bench)
if(BRIDGENAV_FUZZ)
  set(BRIDGENAV_DIRS core sim fuzz)
endif()
foreach(dir ${BRIDGENAV_DIRS})
  if(EXISTS "${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()

if(BRIDGENAV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
