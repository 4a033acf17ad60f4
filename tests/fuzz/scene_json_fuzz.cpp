// libFuzzer target for the scene loader: any input must either parse or throw ct::SceneError. Any other
// exception, a crash, a sanitizer report or a hang is a bug. Mesh `file` paths resolve against tests/data, so
// the seeds' meshes (tetra.obj, garbage.ply, ...) are reachable. Built by the `sanitize` preset (clang).
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)ct::parseSceneText(text, "fuzz.json", CONETRACE_FUZZ_MESH_DIR);
  } catch (const ct::SceneError&) {
    // Bad input, reported with a message: the expected outcome for most inputs.
  }
  return 0;
}
