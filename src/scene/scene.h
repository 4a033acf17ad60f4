// The scene as plain data: what the JSON file says, validated, with meshes loaded and transformed.
// Behaviour lives in the accelerators and estimators; nothing here renders.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/math.h"
#include "core/tone_map.h"

namespace ct {

enum class ShadowMode { Hard, Rays, Cone };
enum class ReflectionMode { Mirror, Rays, Cone };
enum class Aov { Color, Visibility };
/// How shadow cones draw triangle meshes: by their silhouette edges, by their triangles (the reference path), or
/// per surface by triangle count (auto: silhouettes from kSilhouetteAutoTriangles triangles up, a file's
/// meshes counted together).
enum class ConeSilhouettes { Auto, On, Off };
inline constexpr size_t kSilhouetteAutoTriangles = 2000;

/// Mode names ("hard"/"rays"/"cone", "mirror"/"rays"/"cone", "auto"/"on"/"off", "color"/"visibility"), each written once in scene.cpp.
const char* toString(ShadowMode m);
const char* toString(ReflectionMode m);
const char* toString(ConeSilhouettes m);
const char* toString(Aov a);
/// Parses a mode's name; nullopt for anything else.
std::optional<ShadowMode> parseShadowMode(const std::string& s);
std::optional<ReflectionMode> parseReflectionMode(const std::string& s);
std::optional<ConeSilhouettes> parseConeSilhouettes(const std::string& s);
std::optional<Aov> parseAov(const std::string& s);
/// Every name of a mode, in declaration order (for CLI checks and "did you mean" hints).
const std::vector<std::string>& shadowModeNames();
const std::vector<std::string>& reflectionModeNames();
const std::vector<std::string>& coneSilhouettesNames();
const std::vector<std::string>& aovNames();

/// The best shadow / reflection mode implemented; what the scene format's defaults resolve to.
ShadowMode defaultShadowMode();
ReflectionMode defaultReflectionMode();

struct RenderSettings {
  int width = 640;
  int height = 360;
  int spp = 4;
  ShadowMode shadows = defaultShadowMode();
  ReflectionMode reflections = defaultReflectionMode();
  int shadowSamples = 16;
  int glossySamples = 16;
  int coneBuffer = 64;
  std::optional<int> glossyBuffer;  ///< reflection cone buffer N at the first bounce; none = coneBuffer * 3 / 8 (>= 8)
  int glossyGrid = 5;               ///< shading grid M x M of that buffer (clamped to N)
  ConeSilhouettes coneSilhouettes = ConeSilhouettes::Auto;
  int maxDepth = 3;
  uint64_t seed = 0;
};

struct Camera {
  Vec3 eye;
  Vec3 lookAt{0, 0, -1};
  Vec3 up{0, 1, 0};
  float fovDeg = 40;  ///< vertical field of view, degrees, in (0, 180)
};

/// An image a material reads: a file, or the encoded bytes of an image embedded in a model file (a .glb buffer).
struct TextureSource {
  std::string path;  ///< the file; for embedded images a name for messages ("model.glb: image 0")
  std::shared_ptr<const std::string> bytes;  ///< the encoded image (PNG, JPEG, ...) when embedded; else null
  std::string format;  ///< embedded images: the format's file extension ("png", "jpg"), which picks the decoder
};

/// A material as the scene file gives it (plain data; src/materials/ makes the objects that render it).
struct Material {
  /// Which material class renders the data (makeMaterial): Lambert without a specular colour, else Phong with an
  /// exponent, else a perfect mirror.
  enum class Type { Lambert, Phong, Mirror };
  std::string name;
  Color diffuse;                  ///< kd; with a diffuse texture, the factor its texels are multiplied by
  Color specular;                 ///< ks
  std::optional<float> exponent;  ///< Phong exponent e; none = perfect mirror
  Color emission;                 ///< radiance the surface emits (file materials); seen, but lights nothing
  std::optional<uint32_t> diffuseTexture;  ///< index in Scene::textures, looked up at the hit's texture coordinates
  Type type() const { return specular.isBlack() ? Type::Lambert : exponent ? Type::Phong : Type::Mirror; }
};

/// A light as the scene file gives it (plain data; src/lights/ makes the objects that render it). Which fields a
/// type uses, and their units, are listed per field; docs/scene-format.md has the keys.
struct Light {
  enum class Type { Point, Sphere, Quad, Disk, Sun, Spot };
  Type type = Type::Point;
  Vec3 position;     ///< point and spot position, sphere and disk centre, quad origin (a corner)
  float radius = 0;  ///< sphere and disk radius (> 0); spot: radius of its emitting sphere (0: a point)
  Color power;       ///< point, spot: intensity I (W/sr); sphere, quad, disk: radiance L_e; sun: irradiance E (W/m^2)
  Vec3 edge1, edge2;           ///< quad: corners position + s edge1 + t edge2 for s, t in [0, 1]
  Vec3 direction{0, -1, 0};    ///< unit: disk normal (its emitting side), sun direction of travel, spot axis
  float angleDeg = 0.53f;      ///< sun: angular diameter; spot: cone_angle (half-angle of the lit cone), degrees
  float falloffDeg = 0;        ///< spot: falloff_angle, the width of the smooth edge inside cone_angle, degrees
  int objectIndex = 0;  ///< index in the JSON `lights` array
};

struct Sphere {
  Vec3 center;
  float radius = 1;
  uint32_t material = 0;
  int objectIndex = 0;  ///< index in the JSON `objects` array
};

/// Infinite plane through `point` with unit `normal`.
struct Plane {
  Vec3 point;
  Vec3 normal{0, 1, 0};
  uint32_t material = 0;
  int objectIndex = 0;
};

/// Triangle mesh in world space. Quads and inline `triangles` objects are meshes too.
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  ///< per-vertex shading normals (unit), or empty for face normals
  std::vector<std::array<uint32_t, 3>> triangles;
  /// Per-vertex texture coordinates (s, t), or empty: s runs left to right and t top to bottom of an image, as in
  /// glTF (an OBJ's or PLY's v is stored as t = 1 - v).
  std::vector<Vec2> uvs;
  uint32_t material = 0;
  int objectIndex = 0;  ///< the scene file's objects[] entry it came from, for messages
  /// Meshes with one surface id >= 0 are parts of one surface (a file's meshes, one per material), whose faces meet
  /// along the parts' borders; -1: a surface of its own.
  int surface = -1;
  std::string source;  ///< "quad", "triangles" or the mesh file path, for messages

  /// A mesh of the same material, object, surface and source, without vertices or triangles.
  Mesh emptyCopy() const {
    Mesh m;
    m.material = material;
    m.objectIndex = objectIndex;
    m.surface = surface;
    m.source = source;
    return m;
  }

  /// Shading normal of triangle `t` at barycentrics (u, v) (weights 1-u-v, u, v of its vertices): the vertex
  /// normals interpolated and renormalised, or `faceNormal` when the mesh has none (or they cancel out).
  Vec3 shadingNormal(size_t t, float u, float v, const Vec3& faceNormal) const {
    if (normals.empty()) return faceNormal;
    const auto& tri = triangles[t];
    const Vec3 n = normals[tri[0]] * (1 - u - v) + normals[tri[1]] * u + normals[tri[2]] * v;
    const float len = length(n);
    return len > 0 ? n / len : faceNormal;
  }
};

struct Scene {
  Camera camera;
  RenderSettings render;
  Look look;  ///< exposure and tone curve of PNG output (scene `image` keys)
  /// Width / height that a size asked for on one side keeps (applyImageSize): a glTF camera's aspect ratio; 0 for
  /// a scene whose JSON `image` gives the size, where the other side stays as it is.
  double sizeAspect = 0;
  Color background;
  Color ambient;
  std::vector<Material> materials;
  std::vector<TextureSource> textures;  ///< the images materials name, each checked by textureProblem
  std::vector<Light> lights;  ///< in file order: lights[0] is "light 0" of the visibility AOV
  std::vector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<Mesh> meshes;
  std::string sourcePath;  ///< the scene file, for messages
  std::vector<std::string> warnings;  ///< one line per kind of content a file holds that is ignored

  size_t triangleCount() const;
};

}  // namespace ct
