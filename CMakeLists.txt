cmake_minimum_required(VERSION 3.20)
project(jampacker VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Two cores: recompiles must be cheap.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(JAMPACKER_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(JAMPACKER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The sanitizer tree (scripts/asan_tree.sh: build-asan/): clang only; every library gets
# libFuzzer's coverage instrumentation and ASan + UBSan, compiled once for both the fuzz targets
# (tests/fuzz/, linked with libFuzzer) and the gtest binaries (ordinary ASan programs: the
# sanitizer runtime defines the coverage hooks as no-ops).
option(JAMPACKER_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(JAMPACKER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "JAMPACKER_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(GTest REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto SSL)  # SSL: https callbacks (service/callback/)
find_package(CLI11 2 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# libpq: the PostgreSQL stores (only service/store/postgres_db.cpp includes its header).
pkg_check_modules(PQ REQUIRED IMPORTED_TARGET libpq)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # heightmaps (core/planners/heightmap/), header-only
find_package(CGAL 5 REQUIRED)  # irregular items' hulls and meshes (core/shape/, api mesh IO)
# COIN-OR CLP: the equilibrium LPs (core/stability/lp.cpp only).
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
# Bullet Physics, double precision: the settle/shake simulation (sim/ only).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# The robot executor (executor/ only): FCL collisions, OMPL sampling-based planning, OpenCV
# (core + imgproc: the simulated camera; Debian's split -dev packages ship no CMake config).
pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl)
# OMPL: its CMake config lists Boost libraries whose -dev packages it does not depend on; the
# shared library carries its own dependencies, so link it alone.
find_path(JP_OMPL_INCLUDE ompl/config.h PATH_SUFFIXES ompl-1.5 REQUIRED)
find_library(JP_OMPL_LIB ompl REQUIRED)
find_path(JP_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(JP_OPENCV_CORE opencv_core REQUIRED)
find_library(JP_OPENCV_IMGPROC opencv_imgproc REQUIRED)
set(JP_OPENCV_LIBS ${JP_OPENCV_IMGPROC} ${JP_OPENCV_CORE})
# imgcodecs: PNG encoding of plan pictures (service/render/raster.cpp only).
find_library(JP_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)
# KDL: the independent kinematic chain the executor's tests check forward kinematics against.
find_package(orocos_kdl REQUIRED)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(executor)
add_subdirectory(api)
add_subdirectory(service)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
