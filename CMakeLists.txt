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
option(MVRP_PYTHON "Build the Python module mvrp (python/, pybind11)" ON)

# Sanitizers for everything we compile (scripts/sanitize.sh: address,undefined; GCC or Clang).
set(MVRP_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for all targets, e.g. address,undefined")
if(MVRP_SANITIZE)
  add_compile_options(-fsanitize=${MVRP_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${MVRP_SANITIZE})
endif()
# libFuzzer targets in tests/fuzz (scripts/fuzz.sh); Clang only (-DCMAKE_CXX_COMPILER=clang++-14).
# Our libraries get coverage instrumentation (fuzzer-no-link) and ASan+UBSan; the targets link
# libFuzzer's main.
option(MVRP_FUZZ "Build the libFuzzer targets in tests/fuzz (Clang)" OFF)
if(MVRP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MVRP_FUZZ needs Clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(Ceres REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glm REQUIRED)  # render/: the GL-side matrices and uniforms (render/gl_math.h)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Warnings for our own targets only.
add_library(mvrp_warnings INTERFACE)
target_compile_options(mvrp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

add_subdirectory(util)
add_subdirectory(estimator)
add_subdirectory(vision)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(app)
# `import mvrp` (pybind11), when pybind11 is installed (the sanitizer build leaves it out).
if(MVRP_PYTHON)
  add_subdirectory(python)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(MVRP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
