// A shape as every mode needs it: its bounds, its ray hit (an Embree geometry, or its own intersection for the
// unbounded ones), its surface at a hit, its cone-BVH primitives and its drawing into the cone buffers. One class
// per file behind this interface; makeShapes is the one table that makes them from the scene's plain data.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cone/cone.h"
#include "core/math.h"
#include "scene/scene.h"
#include "shapes/cone_primitive.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace ct {

class ConeBuffer;
class MeshTopology;
struct SurfaceTopology;
class Shape;
class SurfaceBuffer;
struct Ray;
struct SurfaceItem;

/// What a ray, or a cone-buffer pixel, found on a surface: a shape's surface point or an emitter.
struct SurfaceHit {
  const Shape* shape = nullptr;  ///< the shape hit; null for an emitter
  bool light = false;  ///< the ray met an emitter (a light, not a shape): geom is the light's index
  uint32_t geom = 0;   ///< the shape's index (RayAccel::shape) or the light's index
  uint32_t prim = 0;   ///< primitive within the shape (a mesh's triangle; 0 otherwise)
  float t = 0;
  Vec3 p;             ///< hit position (world)
  Vec3 ng;            ///< unit geometric normal, as the surface defines it (not yet facing the ray)
  Vec3 ns;            ///< unit shading normal (interpolated for meshes with vertex normals)
  uint32_t material = 0;
};

/// An affine chart of a surface patch onto its texture coordinates: st(origin + d) = st0 + map(d) for d in the
/// patch's plane (the part of d in that plane, least squares, for any d).
struct UvChart {
  Vec3 origin;
  Vec2 st0;
  Vec3 e1, e2;    ///< two edges of the patch from origin
  Vec2 du, dv;    ///< their texture-coordinate differences
  double a11 = 0, a12 = 0, a22 = 0, det = 0;  ///< the edges' Gram matrix and its determinant (> 0)
  /// Texture-coordinate change of the displacement d.
  Vec2 map(const Vec3& d) const {
    const double b1 = dot(d, e1), b2 = dot(d, e2);
    const Vec2 b{static_cast<float>((a22 * b1 - a12 * b2) / det), static_cast<float>((a11 * b2 - a12 * b1) / det)};
    return {b.x * du.x + b.y * dv.x, b.x * du.y + b.y * dv.y};
  }
  /// Texture coordinates of the point p.
  Vec2 at(const Vec3& p) const {
    const Vec2 o = map(p - origin);
    return {st0.x + o.x, st0.y + o.y};
  }
};

/// Embree's id for "no geometry" (RTC_INVALID_GEOMETRY_ID), for shapes traced beside Embree.
inline constexpr unsigned kNoEmbreeGeometry = ~0u;

class Shape {
 public:
  virtual ~Shape() = default;

  /// World-space bounds; infinite for unbounded shapes (planes), which are traced beside Embree (intersect) and
  /// drawn beside the cone BVH (drawShadow, drawSurface with prim 0).
  virtual Bounds3 bounds() const = 0;
  /// True for shapes of infinite extent (bounds() infinite).
  virtual bool unbounded() const { return false; }
  /// Adds the shape's Embree geometry to `scene` (made on `device`) and returns its geometry id; kNoEmbreeGeometry
  /// for unbounded shapes. The geometry may refer to this object: it must outlive the Embree scene.
  virtual unsigned attachEmbree(RTCDeviceTy* device, RTCSceneTy* scene) const = 0;
  /// Unbounded shapes: distance along the ray (any direction length) to the surface in (tMin, tMax], or negative.
  virtual double intersect(const Vec3& /*origin*/, const Vec3& /*dir*/, double /*tMin*/, double /*tMax*/) const {
    return -1;
  }
  /// Unbounded shapes: sets blocked[i] for each of rays[0, n) that meets the surface in (tMin, tMax], leaving the
  /// others as they are. One call per batch of shadow rays; the default asks intersect() ray by ray.
  virtual void occludeN(const Ray* rays, int n, bool* blocked) const;
  /// Fills the surface part of `hit` (p on the surface, ng, ns, material; prim) for a ray that met primitive prim
  /// at distance t, with Embree's barycentrics uv (0 for own intersections). The default takes the point o + t d.
  virtual void rayHit(const Ray& ray, float t, uint32_t prim, Vec2 uv, SurfaceHit& hit) const;
  /// Fills the surface part of `hit` for a point p found on (or within rounding of) primitive prim: a cone-buffer
  /// pixel's point. p is moved onto the surface.
  virtual void pointHit(const Vec3& p, uint32_t prim, SurfaceHit& hit) const = 0;
  /// The texture-coordinate chart of primitive prim; none for shapes without texture coordinates.
  virtual std::optional<UvChart> uvChart(uint32_t /*prim*/) const { return std::nullopt; }
  /// The shape's material (the scene's index).
  virtual uint32_t material() const = 0;

  /// Bounded shapes: appends the primitives the cone BVH holds (object = this shape's index). A shape without a
  /// fast path of its own appends ConePrimitive::Kind::Shape primitives, drawn through drawShadow / drawSurface.
  virtual void appendConePrimitives(uint32_t object, std::vector<ConePrimitive>& out) const = 0;
  /// Draws primitive prim into a shadow cone buffer (reset with `cone`): none when skipped (it misses the cone, or
  /// cannot change the coverage), else whether it covered a pixel.
  virtual std::optional<bool> drawShadow(uint32_t prim, const Cone& cone, ConeBuffer& buffer) const = 0;
  /// Draws primitive prim into a colour buffer (reset with `cone`) as `item`. `ownSide` != 0: the cone starts on
  /// this shape, seen from that side of its winding (+1 front, -1 back); parts that show the apex their other side
  /// are left out. False when skipped (missed the cone or left out).
  virtual bool drawSurface(uint32_t prim, const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item,
                           int ownSide) const = 0;
  /// One line naming primitive prim for cone-view listings ("objects[2] sphere").
  virtual std::string describe(uint32_t prim) const = 0;

  /// Whether a secondary reflection cone from this shape, seen from `viewer`, can see the shape itself (a plane
  /// never does, a sphere only from inside; a mesh may): otherwise the shape is left out of that cone.
  virtual bool seesItself(const Vec3& viewer) const = 0;
  /// A secondary reflection cone starting on this shape (regionNormal: the unit mean normal of its region), its
  /// start disc shrunk where it would reach through the surface.
  virtual Cone fitStartDisc(const Cone& cone, const Vec3& /*regionNormal*/) const { return cone; }
  /// A triangle mesh's edges and closedness, shared by everything that needs them; null for other shapes. For a
  /// part of a surface of several meshes, the surface's: its mesh() is their joined copy, whose triangle numbers
  /// are not this shape's.
  virtual const MeshTopology* meshTopology() const { return nullptr; }
};

using ShapeList = std::vector<std::unique_ptr<Shape>>;

/// The table: the scene's objects as shapes, meshes, then spheres, then planes (index i is shape i everywhere:
/// hits, cone primitives, surface items). Shapes refer to the scene's data, which must outlive them.
ShapeList makeShapes(const Scene& scene);
/// Index in makeShapes(scene) of scene.meshes[m], in every scene: meshes come first.
constexpr uint32_t shapeIndexOfMesh(size_t m) { return uint32_t(m); }
/// The shapes (indices in makeShapes(scene)) of the meshes m with meshes[m] set, as flags.
std::vector<bool> shapesOfMeshes(const Scene& scene, const std::vector<bool>& meshes);

/// The constructors the table calls, one per file.
std::unique_ptr<Shape> makeSphereShape(const Sphere& sphere);
/// A mesh's shape; `surface`: that of the surface it is a part of, whose triangles from `firstTriangle` on are its.
std::unique_ptr<Shape> makeTriangleMeshShape(const Mesh& mesh, std::shared_ptr<const SurfaceTopology> surface,
                                             uint32_t firstTriangle);
std::unique_ptr<Shape> makePlaneShape(const Plane& plane);

}  // namespace ct
