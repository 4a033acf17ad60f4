// libFuzzer target for mesh import: the first byte picks the format (.ply, .obj, .gltf, .glb), the rest is the
// file. importMesh must return a mesh or throw std::runtime_error; a crash, a sanitizer report, a leak or a hang
// is a bug. The file goes to a private temporary folder, so what it refers to (buffers, MTL files) resolves there.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "scene/mesh_import.h"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path shm("/dev/shm");
    std::filesystem::path d = (std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path()) /
                              ("conetrace_mesh_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kExtensions[] = {".ply", ".obj", ".gltf", ".glb"};
  const std::string path = (folder() / (std::string("mesh") + kExtensions[data[0] % 4])).string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    (void)ct::importMesh(path, {});
  } catch (const std::runtime_error&) {
    // Bad input, reported with a message.
  }
  std::filesystem::remove(path);
  return 0;
}
