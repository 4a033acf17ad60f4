#include "accel/silhouette.h"

#include <algorithm>
#include <numeric>

#include "cone/cone_buffer.h"

namespace ct {
namespace {

constexpr uint32_t kLeafSize = 4;
constexpr int kMaxDepth = 60;
/// Angular safety margin (radians) of the normal-cone test, far above the float error of the stored normals.
constexpr double kAngleMargin = 1e-4;

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3d absD(const Vec3d& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }

}  // namespace

SilhouetteMesh::SilhouetteMesh(const Mesh& mesh)
    : m_mesh(&mesh), m_closed(isClosedOriented(mesh)), m_edges(buildMeshEdges(mesh)) {
  m_faceNormals.resize(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3d a = toD(mesh.positions[tri[0]]);
    const Vec3d e1 = toD(mesh.positions[tri[1]]) - a, e2 = toD(mesh.positions[tri[2]]) - a;
    const Vec3d n = cross(e1, e2);
    const double len = length(n);
    // Nearly degenerate faces have no trustworthy normal direction: their nodes are never skipped by facing.
    m_faceNormals[t] = len > 1e-9 * length(e1) * length(e2)
                           ? Vec3{float(n.x / len), float(n.y / len), float(n.z / len)}
                           : Vec3{0, 0, 0};
  }
  m_edgeBounds.resize(m_edges.edges.size());
  for (size_t e = 0; e < m_edges.edges.size(); ++e) {
    const MeshEdges::Edge& ed = m_edges.edges[e];
    for (uint32_t k = 0; k < ed.faceCount; ++k)
      for (const uint32_t v : mesh.triangles[MeshEdges::triangleOf(m_edges.faceRefs[ed.firstFace + k])])
        m_edgeBounds[e].extend(mesh.positions[v]);
  }
  m_order.resize(m_edges.edges.size());
  std::iota(m_order.begin(), m_order.end(), 0u);
  m_nodes.reserve(2 * m_order.size() / kLeafSize + 1);
  if (!m_order.empty()) build(0, uint32_t(m_order.size()), 0);
}

uint32_t SilhouetteMesh::build(uint32_t first, uint32_t count, int depth) {
  const uint32_t index = uint32_t(m_nodes.size());
  m_nodes.emplace_back();
  Node node;
  Bounds3 box, centroids;
  Vec3d sum{};
  bool skippable = true;
  for (uint32_t k = first; k < first + count; ++k) {
    const uint32_t e = m_order[k];
    const MeshEdges::Edge& ed = m_edges.edges[e];
    box.extend(m_edgeBounds[e]);
    centroids.extend(m_edgeBounds[e].center());
    skippable &= !ed.special;
    for (uint32_t f = 0; f < ed.faceCount; ++f) {
      const Vec3& n = m_faceNormals[MeshEdges::triangleOf(m_edges.faceRefs[ed.firstFace + f])];
      skippable &= n.x != 0 || n.y != 0 || n.z != 0;
      sum = sum + toD(n);
    }
  }
  node.lo = box.lo;
  node.hi = box.hi;
  node.skippable = skippable;
  const double len = length(sum);
  if (len > 1e-6) {
    node.axis = {float(sum.x / len), float(sum.y / len), float(sum.z / len)};
    float cosHalf = 1;
    for (uint32_t k = first; k < first + count; ++k) {
      const MeshEdges::Edge& ed = m_edges.edges[m_order[k]];
      for (uint32_t f = 0; f < ed.faceCount; ++f)
        cosHalf = std::min(cosHalf, dot(node.axis, m_faceNormals[MeshEdges::triangleOf(m_edges.faceRefs[ed.firstFace + f])]));
    }
    node.cosHalf = cosHalf;
  }
  if (count <= kLeafSize || depth >= kMaxDepth) {
    node.first = first;
    node.count = count;
    m_nodes[index] = node;
    return index;
  }
  // Median split of the edge centroids along the widest axis.
  const Vec3 ext = centroids.diagonal();
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t half = count / 2;
  std::nth_element(m_order.begin() + first, m_order.begin() + first + half, m_order.begin() + first + count,
                   [&](uint32_t x, uint32_t y) { return m_edgeBounds[x].center()[axis] < m_edgeBounds[y].center()[axis]; });
  node.first = build(first, half, depth + 1);
  node.right = build(first + half, count - half, depth + 1);
  m_nodes[index] = node;
  return index;
}

bool SilhouetteMesh::uniformFacing(const Node& node, const Vec3d& c, const Vec3d& half) const {
  if (node.cosHalf < -1) return false;
  // Every face normal n lies within theta of the axis a, every face point p in the box's bounding ball (centre C,
  // radius R); with d = apex - C at angle phi to a, the angle between n and apex - p is at most theta + phi + beta
  // and at least phi - beta - theta, beta = asin(R / |d|): below 90 degrees all faces face the apex, above none.
  const Vec3d d{-c.x, -c.y, -c.z};
  const double L = length(d), R = length(half);
  if (!(L > R * (1 + 1e-6))) return false;
  const Vec3d a = toD(node.axis);
  const double phi = std::acos(std::clamp(dot(a, d) / L, -1.0, 1.0));
  const double beta = std::asin(std::min(1.0, R / L));
  const double theta = std::acos(std::clamp(double(node.cosHalf), -1.0, 1.0));
  return phi + beta + theta < kPiD / 2 - kAngleMargin || phi - beta - theta > kPiD / 2 + kAngleMargin;
}

void SilhouetteMesh::visitEdge(uint32_t e, ConeBuffer& buffer, const Vec3& apex, Counts& counts,
                               const std::function<void(uint32_t)>& onEdge,
                               const std::function<void(uint32_t)>& onFallback) const {
  const MeshEdges::Edge& ed = m_edges.edges[e];
  const ConeClipVolume& clip = buffer.clipVolume();
  const ConeView& view = buffer.view();
  constexpr uint32_t kDepth = ConeClipVolume::kNear | ConeClipVolume::kFar;
  int multiplicity = 0;
  for (uint32_t k = 0; k < ed.faceCount; ++k) {
    const uint32_t ref = m_edges.faceRefs[ed.firstFace + k];
    const uint32_t t = MeshEdges::triangleOf(ref);
    const auto& tri = m_mesh->triangles[t];
    const Vec3 &v0 = m_mesh->positions[tri[0]], &v1 = m_mesh->positions[tri[1]], &v2 = m_mesh->positions[tri[2]];
    const bool facing = facesPoint(v0, v1, v2, apex);
    if (m_closed && facing) continue;  // the triangle path culls it too
    const uint32_t c0 = clip.outcode(view.toLocal(v0)), c1 = clip.outcode(view.toLocal(v1)),
                   c2 = clip.outcode(view.toLocal(v2));
    if ((c0 | c1 | c2) & kDepth) {
      // Not wholly within the depth range: drawn as a triangle (by its owner edge only), unless wholly outside.
      if ((ref & MeshEdges::kOwner) && !(c0 & c1 & c2 & kDepth)) {
        buffer.drawTriangle(v0, v1, v2);
        ++counts.fallbacks;
        if (onFallback) onFallback(t);
      }
      continue;
    }
    // The face runs along the edge a -> b unless reversed; a face towards the apex counts with the back faces'
    // orientation, i.e. reversed.
    const int sign = (ref & MeshEdges::kReversed) ? -1 : 1;
    multiplicity += facing ? -sign : sign;
  }
  if (multiplicity == 0) return;
  buffer.addEdge(m_mesh->positions[ed.a], m_mesh->positions[ed.b], multiplicity);
  ++counts.edges;
  if (onEdge) onEdge(e);
}

void SilhouetteMesh::draw(ConeBuffer& buffer, const Vec3& apex, Counts& counts, bool bruteForce,
                          const std::function<void(uint32_t)>& onEdge,
                          const std::function<void(uint32_t)>& onFallback) const {
  if (m_nodes.empty()) return;
  if (bruteForce) {
    for (uint32_t e = 0; e < m_edges.edges.size(); ++e) visitEdge(e, buffer, apex, counts, onEdge, onFallback);
    return;
  }
  // The region that matters: the depth range, right of the left guard plane, between the top and bottom guard
  // planes (edges beyond the right guard still cross rows to the right of pixel centres). Planes in world space:
  // local eval a x + b y + c z + d = dot(n_world, p - apex) + d.
  const ConeView& view = buffer.view();
  const ConeClipVolume& clip = buffer.clipVolume();
  struct WorldPlane {
    Vec3d n, absN;
    double d;
  };
  WorldPlane planes[5];
  int planeCount = 0;
  for (const int i : {0, 1, 3, 4, 5}) {
    const ClipPlane& p = clip.plane(i);
    if (i == 1 && !std::isfinite(view.zFar())) continue;
    const Vec3d n = view.dirToWorld({p.a, p.b, p.c});
    planes[planeCount++] = {n, absD(n), p.d};
  }
  const Vec3d axis = view.dirToWorld({0, 0, 1}), absAxis = absD(axis);
  const Vec3d ad = toD(apex);
  uint32_t stack[2 * kMaxDepth + 4];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& node = m_nodes[stack[--sp]];
    const Vec3d lo = toD(node.lo), hi = toD(node.hi);
    const Vec3d c = (lo + hi) * 0.5 - ad, half = (hi - lo) * 0.5;
    bool outside = false;
    for (int k = 0; k < planeCount && !outside; ++k) {
      const WorldPlane& pl = planes[k];
      const double reach = dot(pl.absN, half), centre = dot(pl.n, c);
      const double tol = 1e-7 * (dot(pl.absN, absD(c)) + reach + std::fabs(pl.d));
      outside = centre + reach + pl.d < -tol;
    }
    if (outside) continue;
    if (node.skippable) {
      const double zc = dot(axis, c), ze = dot(absAxis, half), tol = 1e-7 * (std::fabs(zc) + ze);
      const bool inDepth = zc - ze > view.zNear() + tol && zc + ze < view.zFar() - tol;
      if (inDepth && uniformFacing(node, c, half)) continue;
    }
    if (node.count > 0) {
      for (uint32_t k = node.first; k < node.first + node.count; ++k)
        visitEdge(m_order[k], buffer, apex, counts, onEdge, onFallback);
    } else {
      stack[sp++] = node.right;
      stack[sp++] = node.first;
    }
  }
}

}  // namespace ct
