cmake_minimum_required(VERSION 3.25)
project(segheap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# OpenCV: only the modules analysis needs (highgui would drag in libGL, see osmesa notes)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(GSL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)

add_compile_definitions(SEGHEAP_VERSION="${PROJECT_VERSION}"
                        SEGHEAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(src/core)
add_subdirectory(src/analysis)
add_subdirectory(src/synth)
add_subdirectory(src/report)
add_subdirectory(src/cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
