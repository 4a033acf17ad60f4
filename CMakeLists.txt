cmake_minimum_required(VERSION 3.25)
project(conetrace VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(CONETRACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CONETRACE_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(CONETRACE_PYTHON "Build the Python module conetrace (pybind11) when pybind11 is found" ON)
option(CONETRACE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; implies CONETRACE_SANITIZE)" OFF)
option(CONETRACE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's package file lists /usr/include/opencv4 (its OpenCV plugin's headers) among OpenImageIO's include
# folders; CMake refuses a folder that does not exist, and conetrace does not use OpenCV.
get_target_property(CONETRACE_OIIO_INCLUDES OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER CONETRACE_OIIO_INCLUDES EXCLUDE REGEX "/opencv4$")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${CONETRACE_OIIO_INCLUDES}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# Release builds optimise for the build machine's own cores only when asked: CI and users get portable code.
option(CONETRACE_NATIVE "Compile with -march=native" OFF)
add_compile_options(-Wall -Wextra)
if(CONETRACE_NATIVE)
  add_compile_options(-march=native)
endif()
# Sanitized builds (the `sanitize` preset, run by scripts/test.sh): every finding is fatal. With CONETRACE_FUZZ the
# code also gets libFuzzer's coverage instrumentation; the test binaries link without libFuzzer (the sanitizer
# runtime provides the coverage callbacks), so one build serves both the suite and the fuzz targets.
if(CONETRACE_FUZZ)
  set(CONETRACE_SANITIZE ON)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CONETRACE_FUZZ=ON needs clang (libFuzzer); use the sanitize preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(CONETRACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB_RECURSE CONETRACE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER CONETRACE_SOURCES EXCLUDE REGEX "/src/(dist|plugins)/")
add_library(conetrace_lib STATIC ${CONETRACE_SOURCES})
target_include_directories(conetrace_lib PUBLIC src)
target_compile_definitions(conetrace_lib PUBLIC CONETRACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(conetrace_lib
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE embree assimp::assimp OpenEXR::OpenEXR PkgConfig::STB meshoptimizer::meshoptimizer ${CMAKE_DL_LIBS})

# src/plugins: the OpenImageIO texture backend, a plugin that the library loads (dlopen) the first time a scene has a
# texture. OpenImageIO pulls in about 250 shared libraries (OpenCV, ffmpeg, GDAL, ...), which linked directly would
# cost every conetrace process most of a second at start-up. The library looks for it beside the installed binary,
# in this build folder, then in the configured install folder.
add_library(conetrace_oiio MODULE src/plugins/oiio_textures.cpp)
set_target_properties(conetrace_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/plugins")
target_include_directories(conetrace_oiio PRIVATE src)
target_link_libraries(conetrace_oiio PRIVATE OpenImageIO::OpenImageIO fmt::fmt)
add_dependencies(conetrace_lib conetrace_oiio)
set(CONETRACE_PLUGIN_FILE "conetrace_oiio${CMAKE_SHARED_MODULE_SUFFIX}")
file(RELATIVE_PATH CONETRACE_PLUGIN_RELATIVE "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_LIBDIR}/conetrace/${CONETRACE_PLUGIN_FILE}")
set_property(SOURCE src/materials/texture.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  CONETRACE_PLUGIN_RELATIVE="${CONETRACE_PLUGIN_RELATIVE}"
  CONETRACE_PLUGIN_BUILD_PATH="${PROJECT_BINARY_DIR}/plugins/${CONETRACE_PLUGIN_FILE}"
  CONETRACE_PLUGIN_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/conetrace/${CONETRACE_PLUGIN_FILE}")

# src/dist: the render command's process group, one process or the ranks of an MPI job (mpirun).
option(CONETRACE_MPI "Build MPI rendering (mpirun -np N conetrace render ...) when MPI is found" ON)
add_library(conetrace_dist STATIC src/dist/process_group.cpp)
target_link_libraries(conetrace_dist PUBLIC conetrace_lib)
if(CONETRACE_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(CONETRACE_MPI AND MPI_C_FOUND)
  target_sources(conetrace_dist PRIVATE src/dist/mpi_group.cpp)
  target_link_libraries(conetrace_dist PRIVATE MPI::MPI_C)
  # The C API only: without these mpi.h also pulls in the deprecated C++ bindings, which need libmpi_cxx.
  target_compile_definitions(conetrace_dist PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  if(CONETRACE_MPI)
    message(WARNING "MPI not found: conetrace renders in one process only (scripts/install-deps.sh installs OpenMPI)")
  endif()
  target_sources(conetrace_dist PRIVATE src/dist/mpi_unavailable.cpp)
endif()

file(GLOB CONETRACE_APP_SOURCES CONFIGURE_DEPENDS apps/conetrace/*.cpp)
add_executable(conetrace ${CONETRACE_APP_SOURCES})
target_include_directories(conetrace PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(conetrace PRIVATE conetrace_lib conetrace_dist)
# Where `conetrace bench` looks for its scenes after ./scenes: the installed share folder (relative to the binary),
# then, for a binary still inside its build folder (wherever that is), this source tree.
target_compile_definitions(conetrace PRIVATE
  CONETRACE_BUILD_DIR="${PROJECT_BINARY_DIR}"
  CONETRACE_INSTALLED_SCENES="../${CMAKE_INSTALL_DATADIR}/conetrace/scenes"
  CONETRACE_SOURCE_SCENES="${PROJECT_SOURCE_DIR}/scenes")
add_subdirectory(tools)

# Install: the binary, the scenes with their meshes, the documentation and a man page made from --help.
install(TARGETS conetrace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS conetrace_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/conetrace)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/conetrace/scenes)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(CONETRACE_MAN_PAGE ${CMAKE_CURRENT_BINARY_DIR}/conetrace.1)
  add_custom_command(OUTPUT ${CONETRACE_MAN_PAGE}
    COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:conetrace> -DOUTPUT=${CONETRACE_MAN_PAGE} -DHELP2MAN=${HELP2MAN}
            -P ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    DEPENDS conetrace ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    COMMENT "Generating the man page conetrace.1 with help2man")
  add_custom_target(conetrace_man ALL DEPENDS ${CONETRACE_MAN_PAGE})
  install(FILES ${CONETRACE_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man page (scripts/install-deps.sh installs it)")
endif()

if(CONETRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONETRACE_PYTHON)
  # Debian's pybind11, numpy and pytest belong to the system interpreter, which a PATH python (pyenv, venv) may
  # shadow; pass -DPython3_EXECUTABLE=... to choose another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    set_target_properties(conetrace_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
    add_subdirectory(python)
  else()
    message(WARNING "pybind11 or the Python headers not found: no Python module (scripts/install-deps.sh installs them)")
  endif()
endif()
if(CONETRACE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(CONETRACE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
