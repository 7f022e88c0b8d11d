cmake_minimum_required(VERSION 3.20)
project(mvrp_sim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(CTest)  # BUILD_TESTING, on by default
option(MVRP_BUILD_BENCHMARKS "Build the Google Benchmark target mvrp_bench" OFF)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(Ceres REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Warnings for our own targets only.
add_library(mvrp_warnings INTERFACE)
target_compile_options(mvrp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

add_subdirectory(estimator)
add_subdirectory(vision)
add_subdirectory(render)
add_subdirectory(sim)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
