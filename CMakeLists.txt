cmake_minimum_required(VERSION 3.25)
project(conetrace VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CONETRACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CONETRACE_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# Release builds optimise for the build machine's own cores only when asked: CI and users get portable code.
option(CONETRACE_NATIVE "Compile with -march=native" OFF)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CONETRACE_NATIVE)
  add_compile_options(-march=native)
endif()

file(GLOB_RECURSE CONETRACE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(conetrace_lib STATIC ${CONETRACE_SOURCES})
target_include_directories(conetrace_lib PUBLIC src)
target_compile_definitions(conetrace_lib PUBLIC CONETRACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(conetrace_lib
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE embree assimp::assimp OpenEXR::OpenEXR PkgConfig::STB meshoptimizer::meshoptimizer)

file(GLOB CONETRACE_APP_SOURCES CONFIGURE_DEPENDS apps/conetrace/*.cpp)
add_executable(conetrace ${CONETRACE_APP_SOURCES})
target_include_directories(conetrace PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(conetrace PRIVATE conetrace_lib)
add_subdirectory(tools)

if(CONETRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONETRACE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
