// Whole scenes from glTF files (`conetrace render model.glb`): meshes with their materials and node transforms,
// the file's camera (or one framing the bounds), and its point lights. docs/scene-format.md, "glTF scenes".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace ct {

/// Radius of the sphere light a glTF point light becomes, as a fraction of the scene's bounding-box diagonal.
inline constexpr float kGltfLightRadiusFraction = 0.01f;
/// Angular diameter (degrees) of the sun a glTF directional light becomes: the real sun's, for soft shadows.
inline constexpr float kGltfSunAngularDiameterDeg = 0.53f;

/// True when `path` ends in .gltf or .glb (case-insensitive).
bool isGltfPath(const std::string& path);

/// The image size asked for on the command line; the camera's aspect ratio fills in a missing side.
struct GltfImageSize {
  std::optional<int> width, height;
};

/// Sets the sides `size` gives; with Scene::sizeAspect > 0 (a glTF camera's, also through a JSON import) the
/// other side follows it (also when neither is given), else it stays as the scene has it.
void applyImageSize(const GltfImageSize& size, Scene& scene);

/// Loads a glTF file as a scene with default render settings: every mesh (node transforms applied) with the
/// file's materials (file_materials.h), camera 0 (vertical field of view and aspect ratio kept) or, without a
/// camera, one looking at the bounding box from +z (glTF's front) that shows all of it, and every
/// KHR_lights_punctual light: a point light as a sphere light of the same intensity (radius kGltfLightRadiusFraction
/// of the bounds' diagonal, radiance I / (pi r^2)), a spot as a spot of that radius, a directional light as a sun
/// of kGltfSunAngularDiameterDeg. What the file holds that is ignored goes to Scene::warnings,
/// one line per kind, and noLightsWarning when it has no lights unless `lightWarning` leaves that to the caller
/// (a JSON import, whose own lights count too). Files the glTF refers to may also come from `referencedFolders`
/// (a JSON import's `referenced_folders`, mesh_import.h). Throws SceneError ("<file>: <problem>").
enum class GltfLightWarning { IfNone, ByCaller };
Scene loadGltfScene(const std::string& path, const GltfImageSize& size,
                    GltfLightWarning lightWarning = GltfLightWarning::IfNone,
                    const std::vector<std::string>& referencedFolders = {});

/// The warning for a scene from glTF file `path` that ends up without lights.
std::string noLightsWarning(const std::string& path);

}  // namespace ct
