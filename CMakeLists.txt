cmake_minimum_required(VERSION 3.22)
project(hopnav VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the registration core is compute bound.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HOPNAV_BUILD_TESTS "Build the test suite" ON)
option(HOPNAV_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(HOPNAV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
# Unity builds: each library's sources compiled a few at a time, so the heavy
# headers (OpenCV, Fast DDS, nlohmann-json) are parsed once per batch instead
# of once per file. Measured on a clean clone with two cores: set-up and build
# 6 min 51 s -> 6 min 18 s (the tests, one file each, gain nothing).
option(HOPNAV_UNITY_BUILD "Compile each target's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${HOPNAV_UNITY_BUILD})
set(HOPNAV_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread (scripts/sanitize.sh)")

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect video calib3d features2d)
find_package(GDAL 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_compile_options(-Wall -Wextra)

if(HOPNAV_SANITIZE)
  # Stop at the first report, so that a test fails rather than logs.
  add_compile_options(-fsanitize=${HOPNAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HOPNAV_SANITIZE})
endif()
if(HOPNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HOPNAV_FUZZ needs clang (scripts/fuzz.sh sets it)")
  endif()
  # Coverage for the fuzzer in all of hopnav's own code, not only the targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Where the repository's own data lives, so programs and tests find the demo
# map from any working directory.
set(HOPNAV_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
add_subdirectory(node)

if(HOPNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HOPNAV_FUZZ OR HOPNAV_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
