# libFuzzer targets (clang; configured by the `sanitize` preset, which builds the whole library with ASan, UBSan and
# libFuzzer coverage). scripts/test.sh runs each for a bounded time from its committed seed corpus
# (tests/fuzz/corpus/<target>, which holds the regression inputs); see tests/fuzz/README.md.
foreach(target scene_json_fuzz mesh_import_fuzz pipeline_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE conetrace_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE CONETRACE_FUZZ_MESH_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endforeach()
