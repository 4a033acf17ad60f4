// The JSON scene loader: parses a scene file, validates every key and value, loads the meshes it names.
// The format is specified in docs/scene-format.md.
#pragma once

#include <stdexcept>
#include <string>

#include "scene/gltf_scene.h"
#include "scene/scene.h"

namespace ct {

/// Thrown for every bad-input problem. what() is the complete user-facing message:
///  syntax errors:   "<file>:<line>:<column>: <message>"   (line/column 1-based)
///  semantic errors: "<file>: <json path>: <message>"       e.g. "scenes/a.json: objects[2].radius: must be > 0, got -1"
/// A JSON path is dotted keys and [index] subscripts from the root, e.g. `render.spp`, `objects[3].indices[5][2]`,
/// `materials.red.diffuse[1]`; problems with the whole document use the path `(root)`.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads and parses a scene file. Mesh `file` paths are resolved relative to the scene file's folder.
/// Scene::sourcePath is `path`. Throws SceneError (also for an unreadable scene file: "<file>: cannot open ...").
Scene loadSceneFile(const std::string& path);

/// What `conetrace render` and Python's load_scene open: a glTF file (isGltfPath: loadGltfScene), else a JSON
/// scene file (loadSceneFile), with the image size `size` applied (applyImageSize). Throws SceneError.
Scene loadSceneOrGltfFile(const std::string& path, const GltfImageSize& size = {});

/// Parses scene text. `sourceName` is used in messages and as Scene::sourcePath; mesh files are resolved
/// relative to `baseDir` (empty = current directory). Throws SceneError.
Scene parseSceneText(const std::string& text, const std::string& sourceName, const std::string& baseDir);

/// Triangles above which a render with cone shadows or cone reflections gets a warning: every cone draws every
/// primitive inside it, so its cost grows with the triangle count (10 million took 397 s at 64x48).
inline constexpr size_t kConeTriangleWarning = 1'000'000;

/// "warning: <n> triangles with cone shadows/reflections: ..." when scene.render uses a cone mode and the meshes
/// hold more than kConeTriangleWarning triangles; "" otherwise.
std::string coneDensityWarning(const Scene& scene);

/// Levenshtein edit distance (insertions, deletions, substitutions each cost 1); for "did you mean" hints.
size_t editDistance(const std::string& a, const std::string& b);

}  // namespace ct
