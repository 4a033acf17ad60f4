// libFuzzer target for mesh import: the first byte picks the format (.ply, .obj, .gltf, .glb), the rest is the
// file; for .obj the part after the first NUL byte is written as mesh.mtl beside it (`mtllib mesh.mtl` reads it).
// importMesh, asked for the file's materials, must return a mesh or throw std::runtime_error; a crash, a sanitizer
// report, a leak or a hang is a bug. The files go to a private temporary folder, so what they refer to (buffers,
// MTL files, textures) resolves there.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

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
  const std::string mtlPath = (folder() / "mesh.mtl").string();
  std::string_view file(reinterpret_cast<const char*>(data + 1), size - 1), mtl;
  if (data[0] % 4 == 1)
    if (const size_t nul = file.find('\0'); nul != std::string_view::npos) {
      mtl = file.substr(nul + 1);
      file = file.substr(0, nul);
    }
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(file.data(), static_cast<std::streamsize>(file.size()));
  std::ofstream(mtlPath, std::ios::binary | std::ios::trunc).write(mtl.data(), static_cast<std::streamsize>(mtl.size()));
  try {
    ct::MeshFileContents contents;
    (void)ct::importMesh(path, {}, &contents);
  } catch (const std::runtime_error&) {
    // Bad input, reported with a message.
  }
  std::filesystem::remove(path);
  std::filesystem::remove(mtlPath);
  return 0;
}
