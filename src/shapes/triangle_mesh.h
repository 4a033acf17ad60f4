// The triangle mesh: Embree's triangle geometry, one cone primitive per triangle (paper §3.2, §4).
#pragma once

#include <memory>

#include "accel/silhouette.h"
#include "cone/cone_buffer.h"
#include "cone/surface_buffer.h"
#include "scene/mesh_topology.h"
#include "shapes/shape.h"

namespace ct {

class TriangleMeshShape final : public Shape {
 public:
  /// `surface`, when given, is the topology of the surface the mesh is a part of (SurfaceTopology), whose triangles
  /// from `firstTriangle` on are this mesh's: the shape is culled by its parts' closedness and hands it out as its
  /// meshTopology().
  explicit TriangleMeshShape(const Mesh& mesh, std::shared_ptr<const SurfaceTopology> surface = {},
                             uint32_t firstTriangle = 0);

  Bounds3 bounds() const override;
  unsigned attachEmbree(RTCDeviceTy* device, RTCSceneTy* scene) const override;
  void rayHit(const Ray& ray, float t, uint32_t prim, Vec2 uv, SurfaceHit& hit) const override;
  void pointHit(const Vec3& p, uint32_t prim, SurfaceHit& hit) const override;
  std::optional<UvChart> uvChart(uint32_t prim) const override;
  uint32_t material() const override { return m_mesh.material; }
  void appendConePrimitives(uint32_t object, std::vector<ConePrimitive>& out) const override;
  std::optional<bool> drawShadow(uint32_t prim, const Cone& cone, ConeBuffer& buffer) const override;
  bool drawSurface(uint32_t prim, const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item,
                   int ownSide) const override;
  std::string describe(uint32_t prim) const override;
  /// A mesh stays in its own secondary cones, drawn one-sided: only its triangles that show the cone's apex the
  /// winding side the region was seen from (its own surface around the start disc, seen from behind, drops out), so
  /// closed and concave meshes see themselves (exact for consistently wound meshes; a mesh with flipped triangles
  /// may lose those).
  bool seesItself(const Vec3& /*viewer*/) const override { return true; }
  Cone fitStartDisc(const Cone& cone, const Vec3& regionNormal) const override;
  const MeshTopology* meshTopology() const override { return m_topology.get(); }

  /// The fast paths of ConePrimitive::Kind::Triangle, inlined by the primitive dispatch.
  /// Closed parts (closedParts): every ray that meets one crosses a triangle facing away from the apex, so those
  /// alone give the same coverage (back-face culling halves the work on dense meshes).
  static std::optional<bool> drawPrimitiveShadow(const ConePrimitive& p, const Cone& cone, ConeBuffer& buffer) {
    if (p.closedPart && facesPoint(p.v0, p.v1, p.v2, cone.origin)) return std::nullopt;
    return buffer.drawTriangle(p.v0, p.v1, p.v2);
  }
  /// The reflecting mesh itself (ownSide != 0): its faces seen from the other side are the surface the cone starts
  /// from (behind the start disc), or, for a consistently wound mesh, faces no ray from the region can reach first.
  static bool drawPrimitiveSurface(const ConePrimitive& p, const Cone& cone, SurfaceBuffer& buffer,
                                   const SurfaceItem& item, int ownSide) {
    if (ownSide != 0 && !(float(ownSide) * dot(cross(p.v1 - p.v0, p.v2 - p.v0), cone.origin - p.v0) > 0))
      return false;
    buffer.drawTriangle(p.v0, p.v1, p.v2, item);
    return true;
  }

 private:
  /// Triangle `prim` as a cone primitive, closedPart when its part is closed (closedFace).
  ConePrimitive primitive(uint32_t prim, bool closedPart) const;
  /// Whether triangle `prim`'s part is closed (MeshTopology::closedFaces).
  bool closedFace(uint32_t prim) const { return m_topology->closedFaces()[m_firstTriangle + prim] != 0; }
  const Mesh& m_mesh;
  /// The mesh's own topology, or its surface's, whose triangles from m_firstTriangle on are this mesh's. Built on
  /// first use (the first cone BVH that holds the mesh, or its silhouette search): ray shadows never build the
  /// edges it takes, most of a dense mesh's setup.
  std::shared_ptr<const MeshTopology> m_topology;
  uint32_t m_firstTriangle = 0;
};

}  // namespace ct
