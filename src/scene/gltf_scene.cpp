#include "scene/gltf_scene.h"

#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "core/file_extension.h"
#include "scene/file_materials.h"
#include "scene/mesh_import.h"
#include "scene/scene_json.h"

namespace ct {
namespace {

Vec3 toVec3(const aiVector3D& v) { return {v.x, v.y, v.z}; }

/// The node's transform to world space: its own, then each parent's.
aiMatrix4x4 worldTransform(const aiNode* node) {
  aiMatrix4x4 m;
  for (; node != nullptr; node = node->mParent) m = node->mTransformation * m;
  return m;
}

aiMatrix4x4 transformOf(const aiScene& ai, const aiString& name) {
  return worldTransform(ai.mRootNode ? ai.mRootNode->FindNode(name) : nullptr);
}

/// What the scene needs from the file's node hierarchy, copied before assimp flattens it.
struct FileCamera {
  std::string name;
  aiMatrix4x4 world;
  float horizontalFov = 0, aspect = 0;
  bool orthographic = false;
};
struct FileLight {
  std::string name;
  aiLightSourceType type = aiLightSource_UNDEFINED;
  aiMatrix4x4 world;
  aiColor3D color;
  aiVector3D direction;            ///< in the node's frame (glTF: -z)
  float innerCone = 0, outerCone = 0;  ///< spot: half-angles from the axis, radians
};
struct FileNodes {
  std::vector<FileCamera> cameras;
  std::vector<FileLight> lights;
  std::set<std::string> ignored;  // animations, skins, ...
};

FileNodes readNodes(const aiScene& ai) {
  FileNodes f;
  for (unsigned i = 0; i < ai.mNumCameras; ++i) {
    const aiCamera& c = *ai.mCameras[i];
    f.cameras.push_back({c.mName.C_Str(), transformOf(ai, c.mName), c.mHorizontalFOV, c.mAspect, c.mOrthographicWidth > 0});
  }
  for (unsigned i = 0; i < ai.mNumLights; ++i) {
    const aiLight& l = *ai.mLights[i];
    f.lights.push_back({l.mName.C_Str(), l.mType, transformOf(ai, l.mName), l.mColorDiffuse, l.mDirection,
                        l.mAngleInnerCone, l.mAngleOuterCone});
  }
  noteIgnoredGeometry(ai, f.ignored);
  return f;
}

struct Bounds {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  Vec3 centre() const { return (lo + hi) * 0.5f; }
  float diagonal() const { return length(hi - lo); }
};

Bounds boundsOf(const Scene& scene) {
  Bounds b;
  for (const Mesh& m : scene.meshes)
    for (const Vec3& p : m.positions)
      for (int i = 0; i < 3; ++i) b.lo[i] = std::min(b.lo[i], p[i]), b.hi[i] = std::max(b.hi[i], p[i]);
  return b;
}

/// A camera at +z of the bounds' centre (slightly above), far enough that the bounding sphere fits the view.
Camera framingCamera(const Bounds& b, double aspect) {
  Camera c;
  const double halfV = c.fovDeg * kPiD / 360;
  const double half = std::min(halfV, std::atan(std::tan(halfV) * aspect));
  const float radius = std::max(0.5f * b.diagonal(), 1e-3f);
  c.lookAt = b.centre();
  c.eye = c.lookAt + normalize(Vec3{0, 0.25f, 1}) * static_cast<float>(radius / std::sin(half));
  return c;
}

/// Camera 0 of the file (node transform applied) and the image size; framing the bounds without one.
void chooseCamera(const std::vector<FileCamera>& cameras, const Bounds& bounds, const GltfImageSize& size,
                  Scene& scene, std::set<std::string>& ignored) {
  const FileCamera* cam = cameras.empty() ? nullptr : &cameras[0];
  for (size_t i = 1; i < cameras.size(); ++i) ignored.insert(fmt::format("camera '{}'", cameras[i].name));
  if (cam && cam->orthographic) {
    ignored.insert(fmt::format("the orthographic camera '{}' (the view frames the bounds instead)", cam->name));
    cam = nullptr;
  }
  scene.sizeAspect = cam && cam->aspect > 0 ? cam->aspect : 16.0 / 9.0;
  applyImageSize(size, scene);
  if (!cam) {
    scene.camera = framingCamera(bounds, double(scene.render.width) / scene.render.height);
    return;
  }
  // glTF's camera sits at its node's origin looking down -z with +y up. assimp 5.2.5 also copies the node's
  // translation into aiCamera::mPosition (while keeping it in the node), so its camera fields are not used.
  const aiMatrix3x3 rot(cam->world);
  const Vec3 eye = toVec3(cam->world * aiVector3D(0, 0, 0));
  const Vec3 forward = toVec3(rot * aiVector3D(0, 0, -1)), up = toVec3(rot * aiVector3D(0, 1, 0));
  const auto fail = [&](const std::string& why) {
    throw SceneError(fmt::format("{}: camera '{}': {}", scene.sourcePath, cam->name, why));
  };
  if (!isFinite(eye) || !isFinite(forward) || !isFinite(up) || !(length(cross(forward, up)) > 0))
    fail("its node transform is not finite or is degenerate");
  scene.camera.eye = eye;
  scene.camera.lookAt = eye + normalize(forward);
  scene.camera.up = normalize(up);
  // assimp 5.2.5 stores glTF's yfov times the aspect ratio as the horizontal field of view: undo that.
  const double vfovDeg = (cam->aspect > 0 ? cam->horizontalFov / cam->aspect : cam->horizontalFov) * 180 / kPiD;
  if (!(vfovDeg > 0 && vfovDeg < 180)) fail(fmt::format("yfov must be in (0, 180) degrees, got {}", vfovDeg));
  scene.camera.fovDeg = static_cast<float>(vfovDeg);
}

const char* lightKind(aiLightSourceType t) {
  switch (t) {
    case aiLightSource_DIRECTIONAL: return "directional";
    case aiLightSource_SPOT: return "spot";
    case aiLightSource_AMBIENT: return "ambient";
    case aiLightSource_AREA: return "area";
    default: return "unknown";
  }
}

/// KHR_lights_punctual as lights of ours: a point light becomes a sphere light of the same intensity I = colour *
/// intensity (candela), L = I / (pi r^2); a spot light the spot of that intensity with the same radius r (soft
/// shadows), cone_angle = outerConeAngle and falloff_angle = outerConeAngle - innerConeAngle; a directional light
/// the sun of irradiance colour * intensity (lux) and angular diameter kGltfSunAngularDiameterDeg. Other kinds are
/// named in `ignored`.
void addFileLights(const std::vector<FileLight>& lights, float radius, Scene& scene, std::set<std::string>& ignored) {
  std::map<std::string, std::vector<std::string>> skipped;  // kind -> names
  for (size_t i = 0; i < lights.size(); ++i) {
    const FileLight& l = lights[i];
    if (l.type != aiLightSource_POINT && l.type != aiLightSource_SPOT && l.type != aiLightSource_DIRECTIONAL) {
      skipped[lightKind(l.type)].push_back(fmt::format("'{}'", l.name));
      continue;
    }
    auto sane = [](float v) { return std::isfinite(v) && v > 0 ? v : 0.0f; };
    const Color intensity{sane(l.color.r), sane(l.color.g), sane(l.color.b)};
    Light light;
    light.objectIndex = static_cast<int>(i);
    light.position = toVec3(l.world * aiVector3D(0, 0, 0));  // glTF: at its node's origin
    // A point light has no direction (assimp leaves it zero); spots and suns point along the node's -z.
    const Vec3 axis = l.type == aiLightSource_POINT ? Vec3{0, 0, -1} : toVec3(aiMatrix3x3(l.world) * l.direction);
    if (!isFinite(light.position + Vec3{radius, radius, radius}) || !isFinite(axis) || !(length(axis) > 0))
      throw SceneError(fmt::format("{}: light '{}': its node transform is not finite", scene.sourcePath, l.name));
    light.direction = normalize(axis);
    light.power = intensity;
    if (l.type == aiLightSource_DIRECTIONAL) {
      light.type = Light::Type::Sun;
      light.angleDeg = kGltfSunAngularDiameterDeg;
    } else {
      light.type = l.type == aiLightSource_SPOT ? Light::Type::Spot : Light::Type::Sphere;
      light.radius = radius;
      if (l.type == aiLightSource_POINT) light.power = intensity / (kPi * radius * radius);
    }
    if (l.type == aiLightSource_SPOT) {
      light.angleDeg = std::clamp(sane(l.outerCone) * 180 / kPi, 1e-3f, 90.0f);
      light.falloffDeg = std::clamp(light.angleDeg - std::max(0.0f, l.innerCone) * 180 / kPi, 0.0f, light.angleDeg);
    }
    scene.lights.push_back(light);
  }
  if (skipped.empty()) return;
  std::string list;
  for (const auto& [kind, names] : skipped)
    list += fmt::format("{}{} {} ({})", list.empty() ? "" : ", ", names.size(), kind, fmt::join(names, ", "));
  ignored.insert(fmt::format("lights of kinds without a counterpart: {}", list));
}


}  // namespace

bool isGltfPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".gltf" || ext == ".glb";
}

void applyImageSize(const GltfImageSize& size, Scene& scene) {
  RenderSettings& r = scene.render;
  const double aspect = scene.sizeAspect;
  auto side = [](double v) { return static_cast<int>(std::clamp(std::lround(v), 1L, 16384L)); };
  if (size.width) r.width = *size.width;
  if (size.height) r.height = *size.height;
  if (aspect <= 0 || (size.width && size.height)) return;
  if (size.height) r.width = side(r.height * aspect);
  else r.height = side(r.width / aspect);
}

std::string noLightsWarning(const std::string& path) {
  return fmt::format("'{}' holds no point, spot or directional lights", path);
}

Scene loadGltfScene(const std::string& path, const GltfImageSize& size, GltfLightWarning lightWarning,
                    const std::vector<std::string>& referencedFolders) {
  Scene scene;
  scene.sourcePath = path;
  MeshFileContents contents;
  contents.materialPrefix = std::filesystem::path(path).filename().string() + ":";
  FileNodes nodes;
  contents.inspect = [&nodes](const aiScene& ai) { nodes = readNodes(ai); };
  try {
    const Mesh merged = importMesh(path, MeshTransform{}, &contents, referencedFolders);
    addMeshWithFileMaterials(scene, merged, contents.triangleMaterial, contents.materials, contents.textures, 0);
  } catch (const std::exception& e) {
    throw SceneError(fmt::format("{}: {}", path, e.what()));
  }
  std::set<std::string> ignored = contents.ignored;
  ignored.insert(nodes.ignored.begin(), nodes.ignored.end());
  const Bounds bounds = boundsOf(scene);
  chooseCamera(nodes.cameras, bounds, size, scene, ignored);
  addFileLights(nodes.lights, std::max(kGltfLightRadiusFraction * bounds.diagonal(), 1e-4f), scene, ignored);
  if (std::string w = ignoredWarning(path, ignored); !w.empty()) scene.warnings.push_back(w);
  if (lightWarning == GltfLightWarning::IfNone && scene.lights.empty())
    scene.warnings.push_back(noLightsWarning(path));
  return scene;
}

}  // namespace ct
