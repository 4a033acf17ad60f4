# Fuzz targets (libFuzzer, clang only). Not part of the test suite. Build and run:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCONETRACE_FUZZ=ON \
#     -DCONETRACE_BUILD_TESTS=OFF -DCONETRACE_BUILD_BENCH=OFF
#   cmake --build build/fuzz --target scene_json_fuzz
#   mkdir -p build/fuzz/corpus && ./build/fuzz/tests/fuzz/scene_json_fuzz build/fuzz/corpus scenes tests/data/scenes \
#     -dict=tests/fuzz/scene_json.dict -max_total_time=300
# The loader's sources are compiled into the target itself with coverage instrumentation (the rest of
# conetrace_lib is not needed).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CONETRACE_FUZZ=ON needs clang (libFuzzer); configure with CXX=clang++-14")
endif()
add_executable(scene_json_fuzz scene_json_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene_json.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/mesh_import.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene.cpp)
target_include_directories(scene_json_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(scene_json_fuzz PRIVATE CONETRACE_FUZZ_MESH_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_compile_options(scene_json_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(scene_json_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(scene_json_fuzz PRIVATE fmt::fmt nlohmann_json::nlohmann_json assimp::assimp)
