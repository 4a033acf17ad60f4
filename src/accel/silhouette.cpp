#include "accel/silhouette.h"

#include <algorithm>
#include <numeric>

#include "cone/cone_buffer.h"

namespace ct {
namespace {

constexpr uint32_t kLeafSize = 12;  // see docs/cone-tracing.md §4c for the measured alternatives
constexpr int kMaxDepth = 60;
/// Safety margin on a node's normal chord (|n - axis|, about radians), far above the float error of the stored normals.
constexpr double kChordMargin = 1e-4;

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
  for (const MeshEdges::Edge& ed : m_edges.edges)
    m_meanEdgeLength += length(toD(mesh.positions[ed.b]) - toD(mesh.positions[ed.a]));
  if (!m_edges.edges.empty()) m_meanEdgeLength /= double(m_edges.edges.size());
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
  layOutFaces();
}

void SilhouetteMesh::layOutFaces() {
  std::vector<uint32_t> faceOf(m_mesh->triangles.size(), UINT32_MAX);
  m_slots.reserve(m_order.size() + 1);
  m_slotFaces.reserve(m_edges.faceRefs.size());
  for (const uint32_t e : m_order) {
    const MeshEdges::Edge& ed = m_edges.edges[e];
    m_slots.push_back({uint32_t(m_slotFaces.size()), ed.a, ed.b});
    for (uint32_t k = 0; k < ed.faceCount; ++k) {
      const uint32_t ref = m_edges.faceRefs[ed.firstFace + k], t = MeshEdges::triangleOf(ref);
      if (faceOf[t] == UINT32_MAX) {
        faceOf[t] = uint32_t(m_faces.size());
        const auto& tri = m_mesh->triangles[t];
        m_faces.push_back({FacePlane(m_mesh->positions[tri[0]], m_mesh->positions[tri[1]], m_mesh->positions[tri[2]]), t});
      }
      m_slotFaces.push_back(faceOf[t] << 2 | (ref & (MeshEdges::kReversed | MeshEdges::kOwner)));
    }
  }
  m_slots.push_back({uint32_t(m_slotFaces.size()), 0, 0});
  // Only the hierarchy's build needs these.
  m_faceNormals = {};
  m_edgeBounds = {};
}

uint32_t SilhouetteMesh::build(uint32_t first, uint32_t count, int depth) {
  static_assert(sizeof(Node) == 64, "a node is one cache line");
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
    setFacingBound(node, first, count);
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
  build(first, half, depth + 1);  // index + 1
  node.first = build(first + half, count - half, depth + 1);
  m_nodes[index] = node;
  return index;
}

void SilhouetteMesh::setFacingBound(Node& node, uint32_t first, uint32_t count) const {
  const Vec3d centre = (toD(node.lo) + toD(node.hi)) * 0.5, axis = toD(node.axis);
  double chord = 0, lo = INFINITY, hi = -INFINITY;
  for (uint32_t k = first; k < first + count; ++k) {
    const MeshEdges::Edge& ed = m_edges.edges[m_order[k]];
    for (uint32_t f = 0; f < ed.faceCount; ++f) {
      const uint32_t t = MeshEdges::triangleOf(m_edges.faceRefs[ed.firstFace + f]);
      const Vec3d n = toD(m_faceNormals[t]);
      chord = std::max(chord, length(n - axis));
      const double e = dot(n, toD(m_mesh->positions[m_mesh->triangles[t][0]]) - centre);
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
  }
  node.chord = std::nextafter(float(chord + kChordMargin), INFINITY);
  node.offsetLo = std::nextafter(float(lo), -INFINITY);
  node.offsetHi = std::nextafter(float(hi), INFINITY);
}

bool SilhouetteMesh::boxInDepth(const Vec3d& c, const Vec3d& half, const Vec3d& axis, const Vec3d& absAxis,
                                const ConeView& view) {
  const double zc = dot(axis, c), ze = dot(absAxis, half), tol = 1e-7 * (std::fabs(zc) + ze);
  if (!view.hasObliqueFar()) return zc - ze > view.zNear() + tol && zc + ze < view.zFar() - tol;
  // The oblique far plane (a planar light's): the box's largest value of farNormal . (p - apex).
  const Vec3d& n = view.farNormalWorld();
  const double fc = dot(n, c), fe = dot(absD(n), half), ftol = 1e-7 * (std::fabs(fc) + fe);
  return zc - ze > view.zNear() + tol && fc + fe < view.farOffset() - ftol;
}

int SilhouetteMesh::uniformFacing(const Node& node, const Vec3d& c, const Vec3d& half) {
  if (node.chord < 0) return 0;
  // A face with stored unit normal n and vertex v0 faces the apex x when n . (x - v0) > 0. With r = x - centre,
  // n . (x - v0) = n . r - e, e = n . (v0 - centre) in [offsetLo, offsetHi], and n . r within chord |r| of
  // axis . r. The tolerance covers the stored normals' error against the exact winding normal (below 1e-6 rad for
  // the faces of skippable nodes) times |x - v0| <= |r| + |half|, with a wide margin.
  const Vec3d r{-c.x, -c.y, -c.z};
  const double L = length(r), s = dot(toD(node.axis), r), spread = node.chord * L;
  const double tol = 1e-5 * (L + length(half));
  if (s - spread - node.offsetHi > tol) return 1;
  return s + spread - node.offsetLo < -tol ? -1 : 0;
}

void SilhouetteMesh::visitEdge(uint32_t slot, bool inDepth, bool leftward, ConeBuffer& buffer, const Vec3& apex,
                               Counts& counts,
                               const std::function<void(uint32_t)>& onEdge,
                               const std::function<void(uint32_t)>& onFallback) const {
  constexpr uint32_t kDepth = ConeClipVolume::kNear | ConeClipVolume::kFar;
  int multiplicity = 0;
  for (uint32_t k = m_slots[slot].firstFace; k < m_slots[slot + 1].firstFace; ++k) {
    const uint32_t ref = m_slotFaces[k];
    const Face& face = m_faces[ref >> 2];
    const bool facing = face.plane.faces(apex);
    if (m_closed && facing) continue;  // the triangle path culls it too
    if (!inDepth) {
      const ConeClipVolume& clip = buffer.clipVolume();
      const ConeView& view = buffer.view();
      const auto& tri = m_mesh->triangles[face.triangle];
      const Vec3 &v0 = m_mesh->positions[tri[0]], &v1 = m_mesh->positions[tri[1]], &v2 = m_mesh->positions[tri[2]];
      const uint32_t c0 = clip.outcode(view.toLocal(v0)), c1 = clip.outcode(view.toLocal(v1)),
                     c2 = clip.outcode(view.toLocal(v2));
      if ((c0 | c1 | c2) & kDepth) {
        // Not wholly within the depth range: drawn as a triangle (by its owner edge only), unless wholly outside the
        // region (then it covers nothing; testing it here keeps the triangles drawn independent of the search).
        if ((ref & MeshEdges::kOwner) && !(c0 & c1 & c2 & regionCodes(leftward))) {
          buffer.drawTriangle(v0, v1, v2);
          ++counts.fallbacks;
          if (onFallback) onFallback(face.triangle);
        }
        continue;
      }
    }
    // The face runs along the edge a -> b unless reversed; a face towards the apex counts with the back faces'
    // orientation, i.e. reversed.
    const int sign = (ref & MeshEdges::kReversed) ? -1 : 1;
    multiplicity += facing ? -sign : sign;
  }
  if (multiplicity == 0) return;
  drawEdge(slot, multiplicity, leftward, buffer, counts, onEdge);
}

void SilhouetteMesh::drawEdge(uint32_t slot, int multiplicity, bool leftward, ConeBuffer& buffer, Counts& counts,
                              const std::function<void(uint32_t)>& onEdge) const {
  if (!buffer.addEdge(m_mesh->positions[m_slots[slot].a], m_mesh->positions[m_slots[slot].b], multiplicity, leftward))
    return;
  ++counts.edges;
  if (onEdge) onEdge(m_order[slot]);
}

WorldPlane worldPlane(const ConeBuffer& buffer, int i) {
  const ClipPlane& p = buffer.clipVolume().plane(i);
  const Vec3d n = buffer.view().dirToWorld({p.a, p.b, p.c});
  return {n, absD(n), p.d};
}

int regionPlanes(const ConeBuffer& buffer, SilhouetteMesh::Side side, WorldPlane planes[kRegionPlanes]) {
  int count = 0;
  for (const int i : {0, 1, side == SilhouetteMesh::Side::Left ? 2 : 3, 4, 5})
    if (i != 1 || std::isfinite(buffer.view().zFar())) planes[count++] = worldPlane(buffer, i);
  return count;
}

SilhouetteMesh::Side SilhouetteMesh::side(const ConeBuffer& buffer) const {
  if (m_nodes.empty()) return Side::None;
  const Node& root = m_nodes[0];
  const Vec3d lo = toD(root.lo), hi = toD(root.hi);
  const Vec3d c = (lo + hi) * 0.5 - buffer.view().origin(), half = (hi - lo) * 0.5;
  const bool finiteFar = std::isfinite(buffer.view().zFar());
  for (int i = 0; i < ConeClipVolume::kPlanes; ++i)
    if ((i != 1 || finiteFar) && !worldPlane(buffer, i).reaches(c, half)) return Side::None;
  return worldPlane(buffer, 2).beyond(c, half) <= worldPlane(buffer, 3).beyond(c, half) ? Side::Right : Side::Left;
}

void SilhouetteMesh::draw(ConeBuffer& buffer, const Vec3& apex, Counts& counts, bool bruteForce,
                          const std::function<void(uint32_t)>& onEdge,
                          const std::function<void(uint32_t)>& onFallback) const {
  const Side s = side(buffer);
  if (s == Side::None) return;
  const bool leftward = s == Side::Left;
  if (bruteForce) {
    for (uint32_t slot = 0; slot < m_order.size(); ++slot)
      visitEdge(slot, false, leftward, buffer, apex, counts, onEdge, onFallback);
    return;
  }
  // The region that matters (see side()): planes near, far, top, bottom and the uncounted side's.
  const ConeView& view = buffer.view();
  WorldPlane planes[kRegionPlanes];
  const int planeCount = regionPlanes(buffer, s, planes);
  const Vec3d axis = view.dirToWorld({0, 0, 1}), absAxis = absD(axis);
  const Vec3d ad = toD(apex);
  uint32_t stack[2 * kMaxDepth + 4];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const uint32_t index = stack[--sp];
    const Node& node = m_nodes[index];
    const Vec3d lo = toD(node.lo), hi = toD(node.hi);
    const Vec3d c = (lo + hi) * 0.5 - ad, half = (hi - lo) * 0.5;
    const bool inDepth = boxInDepth(c, half, axis, absAxis, view);
    // Faces towards the apex of a closed mesh are culled wherever they lie; otherwise uniform facing proves no
    // edge is drawn only inside the depth range (outside it, faces are drawn as fallback triangles).
    if (node.skippable) {
      const int facing = uniformFacing(node, c, half);
      if ((facing > 0 && m_closed) || (facing != 0 && inDepth)) continue;
    }
    // The region test after the facing test: the faster order (docs/cone-tracing.md §4c).
    bool outside = false;
    for (int k = 0; k < planeCount && !outside; ++k) outside = !planes[k].reaches(c, half);
    if (outside) continue;
    if (node.count > 0) {
      for (uint32_t k = node.first; k < node.first + node.count; ++k)
        visitEdge(k, inDepth, leftward, buffer, apex, counts, onEdge, onFallback);
    } else {
      stack[sp++] = node.first;
      stack[sp++] = index + 1;
    }
  }
}

}  // namespace ct
