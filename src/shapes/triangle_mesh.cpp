#include "shapes/triangle_mesh.h"

#include <embree3/rtcore.h>
#include <fmt/core.h>

#include <algorithm>

#include "accel/ray_accel.h"
#include "scene/mesh_topology.h"

namespace ct {
namespace {

/// A secondary cone of a mesh region, its start disc shrunk to stay above the region's mean tangent plane (unit
/// normal n; makeSecondaryCone puts the disc's centre c spawnOffset(c) above it): the disc is perpendicular to the
/// axis, so for grazing reflections it reaches below the surface, and its rays there pass behind the mesh (drawn
/// one-sided) and see what is outside. The disc's lowest point lies spawnOffset - r0 sin(alpha) above the plane,
/// alpha the angle between axis and normal.
Cone discAbovePlane(const Cone& cone, const Vec3& n) {
  const Vec3 c = cone.origin + cone.axis * cone.tMin;
  const float cosAlpha = std::clamp(dot(cone.axis, n), -1.0f, 1.0f);
  const float sinAlpha = std::sqrt(std::max(0.0f, 1.0f - cosAlpha * cosAlpha));
  const float r0 = cone.tMin * cone.spread, lift = spawnOffset(c);
  const float fit = std::max(0.999f * lift / std::max(sinAlpha, 1e-6f), 0.25f * lift);
  return r0 <= fit ? cone : Cone::fromDisc(c, cone.axis, cone.spread, fit, INFINITY);
}

}  // namespace

TriangleMeshShape::TriangleMeshShape(const Mesh& mesh, std::shared_ptr<const SurfaceTopology> surface,
                                     uint32_t firstTriangle)
    : m_mesh(mesh),
      m_topology(surface ? std::shared_ptr<const MeshTopology>(surface, &surface->topology)
                         : std::make_shared<const MeshTopology>(mesh)),
      m_firstTriangle(surface ? firstTriangle : 0) {}

Bounds3 TriangleMeshShape::bounds() const {
  Bounds3 b;
  for (const auto& tri : m_mesh.triangles)
    for (uint32_t v : tri) b.extend(m_mesh.positions.at(v));
  return b;
}

unsigned TriangleMeshShape::attachEmbree(RTCDeviceTy* device, RTCSceneTy* scene) const {
  if (m_mesh.triangles.empty()) return kNoEmbreeGeometry;
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), m_mesh.positions.size()));
  for (size_t i = 0; i < m_mesh.positions.size(); ++i) {
    v[3 * i + 0] = m_mesh.positions[i].x;
    v[3 * i + 1] = m_mesh.positions[i].y;
    v[3 * i + 2] = m_mesh.positions[i].z;
  }
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), m_mesh.triangles.size()));
  for (size_t i = 0; i < m_mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = m_mesh.triangles[i][k];
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  return id;
}

void TriangleMeshShape::rayHit(const Ray& /*ray*/, float /*t*/, uint32_t prim, Vec2 uv, SurfaceHit& hit) const {
  const auto& tri = m_mesh.triangles[prim];
  const Vec3& a = m_mesh.positions[tri[0]];
  const Vec3& b = m_mesh.positions[tri[1]];
  const Vec3& c = m_mesh.positions[tri[2]];
  hit.prim = prim;
  hit.p = a + (b - a) * uv.x + (c - a) * uv.y;
  hit.ng = normalize(cross(b - a, c - a));
  hit.ns = m_mesh.shadingNormal(prim, uv.x, uv.y, hit.ng);
  hit.material = m_mesh.material;
}

void TriangleMeshShape::pointHit(const Vec3& point, uint32_t prim, SurfaceHit& hit) const {
  const auto& tri = m_mesh.triangles[prim];
  const Vec3 &a = m_mesh.positions[tri[0]], &b = m_mesh.positions[tri[1]], &c = m_mesh.positions[tri[2]];
  const Vec3 e1 = b - a, e2 = c - a;
  hit.prim = prim;
  hit.ng = normalize(cross(e1, e2));
  // Barycentrics of the point in the triangle's plane.
  const Vec3 p = point - hit.ng * dot(point - a, hit.ng);
  const Vec3 d = p - a;
  const float d00 = dot(e1, e1), d01 = dot(e1, e2), d11 = dot(e2, e2), d20 = dot(d, e1), d21 = dot(d, e2);
  const float den = d00 * d11 - d01 * d01;
  float u = den != 0 ? (d11 * d20 - d01 * d21) / den : 0.0f;
  float v = den != 0 ? (d00 * d21 - d01 * d20) / den : 0.0f;
  u = std::clamp(u, 0.0f, 1.0f);
  v = std::clamp(v, 0.0f, 1.0f - u);
  hit.p = a + e1 * u + e2 * v;
  hit.ns = m_mesh.shadingNormal(prim, u, v, hit.ng);
  hit.material = m_mesh.material;
}

std::optional<UvChart> TriangleMeshShape::uvChart(uint32_t prim) const {
  if (m_mesh.uvs.empty()) return std::nullopt;
  const auto& tri = m_mesh.triangles[prim];
  UvChart c;
  c.origin = m_mesh.positions[tri[0]];
  c.e1 = m_mesh.positions[tri[1]] - c.origin;
  c.e2 = m_mesh.positions[tri[2]] - c.origin;
  c.a11 = dot(c.e1, c.e1), c.a12 = dot(c.e1, c.e2), c.a22 = dot(c.e2, c.e2);
  c.det = c.a11 * c.a22 - c.a12 * c.a12;
  if (!(c.det > 0)) return std::nullopt;
  const Vec2 uv0 = m_mesh.uvs[tri[0]], uv1 = m_mesh.uvs[tri[1]], uv2 = m_mesh.uvs[tri[2]];
  c.st0 = uv0;
  c.du = {uv1.x - uv0.x, uv1.y - uv0.y};
  c.dv = {uv2.x - uv0.x, uv2.y - uv0.y};
  return c;
}

ConePrimitive TriangleMeshShape::primitive(uint32_t prim, bool closedPart) const {
  const auto& tri = m_mesh.triangles[prim];
  ConePrimitive p;
  p.kind = ConePrimitive::Kind::Triangle;
  p.closedPart = closedPart;
  p.prim = prim;
  p.v0 = m_mesh.positions.at(tri[0]);
  p.v1 = m_mesh.positions.at(tri[1]);
  p.v2 = m_mesh.positions.at(tri[2]);
  return p;
}

void TriangleMeshShape::appendConePrimitives(uint32_t object, std::vector<ConePrimitive>& out) const {
  for (uint32_t t = 0; t < m_mesh.triangles.size(); ++t) {
    out.push_back(primitive(t, closedFace(t)));
    out.back().object = object;
  }
}

std::optional<bool> TriangleMeshShape::drawShadow(uint32_t prim, const Cone& cone, ConeBuffer& buffer) const {
  return drawPrimitiveShadow(primitive(prim, closedFace(prim)), cone, buffer);
}

bool TriangleMeshShape::drawSurface(uint32_t prim, const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item,
                                    int ownSide) const {
  return drawPrimitiveSurface(primitive(prim, false), cone, buffer, item, ownSide);  // surfaces are not culled
}

std::string TriangleMeshShape::describe(uint32_t prim) const {
  return fmt::format("objects[{}] {} triangle {}", m_mesh.objectIndex, m_mesh.source, prim);
}

Cone TriangleMeshShape::fitStartDisc(const Cone& cone, const Vec3& regionNormal) const {
  return discAbovePlane(cone, regionNormal);
}

std::unique_ptr<Shape> makeTriangleMeshShape(const Mesh& mesh, std::shared_ptr<const SurfaceTopology> surface,
                                             uint32_t firstTriangle) {
  return std::make_unique<TriangleMeshShape>(mesh, std::move(surface), firstTriangle);
}

}  // namespace ct
