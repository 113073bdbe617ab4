cmake_minimum_required(VERSION 3.25)
project(segheap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# SEGHEAP_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer over everything (scripts/sanitize.sh).
# SEGHEAP_FUZZ: the same, with libFuzzer's coverage, for fuzz/ (clang only; scripts/fuzz.sh).
option(SEGHEAP_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEGHEAP_FUZZ "build fuzz/ as libFuzzer fuzzers (clang)" OFF)
if(SEGHEAP_SANITIZE OR SEGHEAP_FUZZ)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${sanitizers})
  add_link_options(-fsanitize=address,undefined)
endif()
if(SEGHEAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEGHEAP_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -g -DNDEBUG")

# OpenCV: only the modules analysis needs (highgui would drag in libGL, see osmesa notes)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(GSL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

# SEGHEAP_SOURCE_DIR serves executables run from this build tree only (core/assets.cpp); an
# installed segheap finds its data beside itself
add_compile_definitions(SEGHEAP_VERSION="${PROJECT_VERSION}"
                        SEGHEAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                        SEGHEAP_BINARY_DIR="${PROJECT_BINARY_DIR}")

add_subdirectory(src/core)
add_subdirectory(src/geometry)
add_subdirectory(src/dem)
add_subdirectory(src/scenario)
add_subdirectory(src/snapshot)
add_subdirectory(src/render)
add_subdirectory(src/analysis)
add_subdirectory(src/synth)
add_subdirectory(src/report)
add_subdirectory(src/study)
add_subdirectory(src/cli)

include(packaging.cmake)

include(CTest)
if(BUILD_TESTING AND NOT SEGHEAP_FUZZ)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)

find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT SEGHEAP_FUZZ AND NOT SEGHEAP_SANITIZE)  # (benchmarks under a sanitizer measure nothing)
  add_subdirectory(bench)
endif()
