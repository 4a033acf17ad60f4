// Reading untrusted input files (scenes, meshes and the files meshes refer to): only regular files, only up to a
// documented size, never blocking on a FIFO or reading a device such as /dev/zero forever.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ct {

/// Size limits (docs/scene-format.md, "Limits").
inline constexpr std::uintmax_t kMaxSceneFileBytes = 64ull << 20;  ///< 64 MiB
inline constexpr std::uintmax_t kMaxMeshFileBytes = 1ull << 30;    ///< 1 GiB, also each file a mesh refers to

/// Why `path` cannot be read as an input of at most `maxBytes`, or "" when it can: "no such file",
/// "is a directory", "is not a regular file (a FIFO, device or socket)", "is <n> bytes, more than the limit of
/// <maxBytes> bytes", "cannot open for reading: <errno text>". Never blocks (a FIFO is not opened for reading).
std::string inputFileProblem(const std::string& path, std::uintmax_t maxBytes);

/// The whole content of `path`, checked as inputFileProblem (also against a file that grows while read).
/// Throws std::runtime_error whose message is the problem alone (the caller names the file).
std::string readInputFile(const std::string& path, std::uintmax_t maxBytes);

/// May a file that a mesh file refers to (a glTF buffer or image, an MTL library, a texture) be opened?
struct ReferencedFileCheck {
  std::string problem;   ///< "" when it may; else the whole reason, naming the file
  bool missing = false;  ///< the problem is only that the file, inside an allowed folder, does not exist
};

/// Checks `path` (as it will be opened: absolute or relative to the working directory), referred to by the mesh
/// file `meshPath`. It may be opened when, with `..` and symbolic links resolved, it lies inside the mesh file's own
/// folder or inside one of `extraFolders` (the scene's `referenced_folders`, resolved against the scene's folder),
/// and is a regular file of at most kMaxMeshFileBytes. Problems: "it refers to '<path>', outside the mesh's folder
/// '<folder>'" (plus " and the scene's referenced_folders" when there are some), "it refers to '<path>', which does
/// not exist", "'<path>' <inputFileProblem>".
ReferencedFileCheck checkReferencedFile(const std::string& path, const std::string& meshPath,
                                        const std::vector<std::string>& extraFolders);

}  // namespace ct
