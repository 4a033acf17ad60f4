#include "accel/silhouette.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <map>

#include <tbb/parallel_invoke.h>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "cone/cone_buffer.h"

namespace ct {
namespace {

constexpr uint32_t kLeafSize = 12;  // see docs/cone-tracing.md §4c for the measured alternatives
constexpr uint32_t kParallelEdges = 1u << 16;  // subtrees of this many edges build their two halves in parallel
/// Nodes of up to this many edges take their facing bound from their faces; larger ones merge their children's,
/// which is looser but spares the build a pass over every face per level.
constexpr uint32_t kExactFacingEdges = 2048;
static_assert(kExactFacingEdges >= kLeafSize, "leaves are summarised from their edges");
/// Safety margin on a node's normal chord (|n - axis|, about radians), far above the float error of the stored normals.
constexpr double kChordMargin = 1e-4;

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3d absD(const Vec3d& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }

/// A clip plane of a cone buffer in world space: inside where n . (p - apex) + d >= 0.
struct WorldPlane {
  Vec3d n, absN;
  double d;
  /// False when the box (centre c relative to the apex, half extent `half`) lies wholly outside, with a relative
  /// tolerance that keeps the test conservative.
  bool reaches(const Vec3d& c, const Vec3d& half) const {
    const double reach = dot(absN, half), centre = dot(n, c);
    return centre + reach + d >= -1e-7 * (dot(absN, Vec3d{std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)}) + reach +
                                          std::fabs(d));
  }
  /// How far the box reaches beyond the plane (in the plane's units; <= 0 when it does not).
  double beyond(const Vec3d& c, const Vec3d& half) const { return -(dot(n, c) - dot(absN, half) + d); }
};

/// A face's unit normal as the hierarchy stores it, rounded to float; zero for nearly degenerate faces, which have
/// no trustworthy direction (their nodes are never skipped by facing).
Vec3 storedNormal(const Mesh& mesh, const std::array<uint32_t, 3>& tri) {
  const Vec3d a = toD(mesh.positions[tri[0]]);
  const Vec3d e1 = toD(mesh.positions[tri[1]]) - a, e2 = toD(mesh.positions[tri[2]]) - a;
  const Vec3d n = cross(e1, e2);
  const double len = length(n);
  return len > 1e-9 * length(e1) * length(e2) ? Vec3{float(n.x / len), float(n.y / len), float(n.z / len)}
                                               : Vec3{0, 0, 0};
}

constexpr int kRegionPlanes = 6;
/// The region test for the elements of the lane mask `lanes`, given per plane k (regionPlanes' order) the masks
/// `reach[k]` of those that reach its inside and `inside[k]` of those that lie wholly inside it: an element matters
/// when it reaches the near, far and escape planes, and either reaches the inside of the other three or may lie
/// beyond the counted side's plane and cross the escape plane.
uint32_t regionMatters(uint32_t lanes, int count, const uint32_t* reach, const uint32_t* inside) {
  const int c = count - 4;  // counted side, other side, escape, other of top and bottom
  for (int k = 0; k < c; ++k) lanes &= reach[k];
  lanes &= reach[c + 2];
  return lanes & ((reach[c] & reach[c + 1] & reach[c + 3]) | (~inside[c] & ~inside[c + 2]));
}

}  // namespace

/// The binary hierarchy's node counts over the edge counts that occur in it (median splits down to kLeafSize).
struct SilhouetteMesh::NodeCounts {
  std::map<uint32_t, uint32_t> nodes;
  /// Nodes of the subtree over `count` edges, memoised.
  uint32_t of(uint32_t count) {
    const auto known = nodes.find(count);
    if (known != nodes.end()) return known->second;
    const uint32_t n = count <= kLeafSize ? 1 : 1 + of(count / 2) + of(count - count / 2);
    nodes[count] = n;
    return n;
  }
  /// A count `of` met.
  uint32_t at(uint32_t count) const { return nodes.at(count); }
};

SilhouetteMesh::SilhouetteMesh(const Mesh& mesh) : m_ownTopology(std::make_unique<MeshTopology>(mesh)) {
  prepare(*m_ownTopology);
}

SilhouetteMesh::SilhouetteMesh(const MeshTopology& topology) { prepare(topology); }

void SilhouetteMesh::prepare(const MeshTopology& topology) {
  m_mesh = &topology.mesh();
  m_edges = &topology.edges();
  m_closedFaces = &topology.closedFaces();
  const Mesh& mesh = *m_mesh;
  m_faceNormals.resize(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) m_faceNormals[t] = storedNormal(mesh, mesh.triangles[t]);
  m_edgeBounds.resize(m_edges->edges.size());
  for (size_t e = 0; e < m_edges->edges.size(); ++e) {
    const MeshEdges::Edge& ed = m_edges->edges[e];
    for (uint32_t k = 0; k < ed.faceCount; ++k)
      for (const uint32_t v : mesh.triangles[MeshEdges::triangleOf(m_edges->faceRefs[ed.firstFace + k])])
        m_edgeBounds[e].extend(mesh.positions[v]);
  }
  m_keys.resize(m_edges->edges.size());
  for (uint32_t e = 0; e < m_keys.size(); ++e) m_keys[e] = {m_edgeBounds[e].center(), e};
  if (!m_keys.empty()) {
    NodeCounts nodes;
    m_nodes.resize(nodes.of(uint32_t(m_keys.size())));
    build(0, 0, uint32_t(m_keys.size()), nodes);
  }
  m_order.resize(m_keys.size());
  for (size_t k = 0; k < m_keys.size(); ++k) m_order[k] = m_keys[k].edge;
  // Only the hierarchy's build needs these.
  m_keys = {};
  m_faceNormals = {};
  m_edgeBounds = {};
  layOutFaces();
  const std::vector<uint32_t> leafOf = buildLeaves();
  if (!m_nodes.empty()) {
    m_rootLo = m_nodes[0].lo;
    m_rootHi = m_nodes[0].hi;
    if (m_nodes[0].count > 0) {  // a lone leaf: one record of one lane
      m_wide.emplace_back();
      setLane(m_wide[0], 0, 0, leafOf);
    } else {
      buildWide(0, leafOf);
    }
  }
  m_nodes = {};  // the search reads only the wide records
}

void SilhouetteMesh::layOutFaces() {
  std::vector<uint32_t> faceOf(m_mesh->triangles.size(), UINT32_MAX);
  m_slots.reserve(m_order.size() + 1);
  m_slotFaces.reserve(m_edges->faceRefs.size());
  for (const uint32_t e : m_order) {
    const MeshEdges::Edge& ed = m_edges->edges[e];
    m_slots.push_back({uint32_t(m_slotFaces.size()), ed.a, ed.b});
    for (uint32_t k = 0; k < ed.faceCount; ++k) {
      const uint32_t ref = m_edges->faceRefs[ed.firstFace + k], t = MeshEdges::triangleOf(ref);
      if (faceOf[t] == UINT32_MAX) {
        faceOf[t] = uint32_t(m_faces.size());
        const auto& tri = m_mesh->triangles[t];
        m_faces.push_back({FacePlane(m_mesh->positions[tri[0]], m_mesh->positions[tri[1]], m_mesh->positions[tri[2]]),
                           t, (*m_closedFaces)[t]});
      }
      m_slotFaces.push_back(faceOf[t] << 2 | (ref & (MeshEdges::kReversed | MeshEdges::kOwner)));
    }
  }
  m_slots.push_back({uint32_t(m_slotFaces.size()), 0, 0});
}

bool SilhouetteMesh::setAxis(Node& node, const Vec3d& sum) {
  const double len = length(sum);
  if (!(len > 1e-6)) return false;
  node.axis = {float(sum.x / len), float(sum.y / len), float(sum.z / len)};
  return true;
}

void SilhouetteMesh::summarise(Node& node, uint32_t first, uint32_t count, Vec3d& sum) const {
  Bounds3 box;
  bool skippable = true, closed = true;
  for (uint32_t k = first; k < first + count; ++k) {
    const uint32_t e = m_keys[k].edge;
    const MeshEdges::Edge& ed = m_edges->edges[e];
    box.extend(m_edgeBounds[e]);
    skippable &= !ed.special;
    for (uint32_t f = 0; f < ed.faceCount; ++f) {
      const uint32_t t = MeshEdges::triangleOf(m_edges->faceRefs[ed.firstFace + f]);
      const Vec3& n = m_faceNormals[t];
      skippable &= n.x != 0 || n.y != 0 || n.z != 0;
      closed &= (*m_closedFaces)[t] != 0;
      sum = sum + toD(n);
    }
  }
  node.lo = box.lo;
  node.hi = box.hi;
  node.skippable = skippable;
  node.closed = closed;
  if (setAxis(node, sum)) setFacingBound(node, first, count);
}

void SilhouetteMesh::mergeChildren(Node& node, const Node& a, const Node& b, const Vec3d& sum) {
  node.lo = vmin(a.lo, b.lo);
  node.hi = vmax(a.hi, b.hi);
  node.skippable = a.skippable && b.skippable;
  node.closed = a.closed && b.closed;
  if (setAxis(node, sum)) mergeFacingBound(node, a, b);
}

Vec3d SilhouetteMesh::build(uint32_t index, uint32_t first, uint32_t count, const NodeCounts& nodes) {
  static_assert(sizeof(Node) == 64, "a node is one cache line");
  // Nodes of up to kExactFacingEdges edges are summarised from their edges; larger ones from their children once
  // those are built, so that only the sort keys are read per level.
  Node node;
  const bool exact = count <= kExactFacingEdges;
  Vec3d sum{};
  if (exact) summarise(node, first, count, sum);
  if (count <= kLeafSize) {
    node.first = first;
    node.count = count;
    m_nodes[index] = node;
    return sum;
  }
  // Median split of the edge centroids along the widest axis.
  Bounds3 centroids;
  for (uint32_t k = first; k < first + count; ++k) centroids.extend(m_keys[k].centre);
  const Vec3 ext = centroids.diagonal();
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const uint32_t half = count / 2;
  std::nth_element(m_keys.begin() + first, m_keys.begin() + first + half, m_keys.begin() + first + count,
                   [&](const SortKey& x, const SortKey& y) { return x.centre[axis] < y.centre[axis]; });
  // The left child follows its parent; the right one follows the left subtree, whose size the counts fix.
  node.first = index + 1 + nodes.at(half);
  m_nodes[index] = node;
  Vec3d sums[2];
  const auto left = [&] { sums[0] = build(index + 1, first, half, nodes); };
  const auto right = [&] { sums[1] = build(node.first, first + half, count - half, nodes); };
  if (count >= kParallelEdges) {
    tbb::parallel_invoke(left, right);
  } else {
    left();
    right();
  }
  if (exact) return sum;
  mergeChildren(m_nodes[index], m_nodes[index + 1], m_nodes[node.first], sums[0] + sums[1]);
  return sums[0] + sums[1];
}

void SilhouetteMesh::mergeFacingBound(Node& node, const Node& a, const Node& b) {
  // A child's normals n lie within its chord of its axis a_c, so |n - axis| <= chord_c + |a_c - axis|, and the
  // offset from this node's centre C is n . (v0 - C) = e_c + n . (C_c - C) with n . d within a_c . d +- chord_c |d|.
  const Vec3d centre = (toD(node.lo) + toD(node.hi)) * 0.5, axis = toD(node.axis);
  double chord = 0, lo = INFINITY, hi = -INFINITY;
  for (const Node* c : {&a, &b}) {
    if (c->chord < 0) return;  // a child without a bound: none for this node either
    const Vec3d ac = toD(c->axis), d = (toD(c->lo) + toD(c->hi)) * 0.5 - centre;
    const double along = dot(ac, d), spread = double(c->chord) * length(d);
    // The double rounding of these sums, far below the floats' outward rounding but not relative to it.
    const double margin = 1e-12 * (dot(absD(ac), absD(d)) + spread + std::fabs(c->offsetLo) + std::fabs(c->offsetHi));
    chord = std::max(chord, double(c->chord) + length(ac - axis) * (1 + 1e-12));
    lo = std::min(lo, double(c->offsetLo) + along - spread - margin);
    hi = std::max(hi, double(c->offsetHi) + along + spread + margin);
  }
  node.chord = std::nextafter(float(chord), INFINITY);
  node.offsetLo = std::nextafter(float(lo), -INFINITY);
  node.offsetHi = std::nextafter(float(hi), INFINITY);
}

void SilhouetteMesh::setFacingBound(Node& node, uint32_t first, uint32_t count) const {
  const Vec3d centre = (toD(node.lo) + toD(node.hi)) * 0.5, axis = toD(node.axis);
  double chord = 0, lo = INFINITY, hi = -INFINITY;
  for (uint32_t k = first; k < first + count; ++k) {
    const MeshEdges::Edge& ed = m_edges->edges[m_keys[k].edge];
    for (uint32_t f = 0; f < ed.faceCount; ++f) {
      const uint32_t t = MeshEdges::triangleOf(m_edges->faceRefs[ed.firstFace + f]);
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

std::vector<uint32_t> SilhouetteMesh::buildLeaves() {
  std::vector<uint32_t> leafOf(m_nodes.size(), UINT32_MAX);
  for (uint32_t index = 0; index < m_nodes.size(); ++index) {
    if (m_nodes[index].count == 0) continue;
    leafOf[index] = uint32_t(m_leaves.size());
    m_leaves.push_back(makeLeaf(m_nodes[index]));
  }
  return leafOf;
}

SilhouetteMesh::Leaf SilhouetteMesh::makeLeaf(const Node& node) {
  static_assert(kLeafSize <= kMaxLeafSlots, "a leaf's edges fit the masks' bits");
  Leaf leaf{node.first, node.count, uint32_t(m_faceQuads.size()), 0, 0, 0, 0};
  // The leaf's distinct faces (indices into m_faces) and their edge masks: at most two faces per simple edge.
  std::array<uint32_t, 2 * kLeafSize> faces, first, second;
  size_t faceCount = 0;
  for (uint32_t k = 0; k < node.count; ++k) {
    const uint32_t slot = node.first + k, begin = m_slots[slot].firstFace;
    const uint32_t reversed = m_slotFaces[begin] & MeshEdges::kReversed;
    if (m_slots[slot + 1].firstFace - begin != 2 || (m_slotFaces[begin + 1] & MeshEdges::kReversed) == reversed) {
      leaf.general |= 1u << k;
      continue;
    }
    if (reversed) leaf.reversed |= 1u << k;
    if (!m_faces[m_slotFaces[begin] >> 2].closed) leaf.open |= 1u << k;  // both faces lie in one part
    for (uint32_t j = 0; j < 2; ++j) {
      const uint32_t face = m_slotFaces[begin + j] >> 2;
      const size_t local = size_t(std::find(faces.begin(), faces.begin() + faceCount, face) - faces.begin());
      if (local == faceCount) {
        faces[faceCount] = face;
        first[faceCount] = second[faceCount] = 0;
        ++faceCount;
      }
      (j == 0 ? first : second)[local] |= 1u << k;
    }
  }
  leaf.faceCount = uint32_t(faceCount);
  // The filter's error bound needs each float component to carry the double's relative precision: zero or normal.
  const auto keepsPrecision = [](double v) { return v == 0 || std::isnormal(float(v)); };
  for (size_t j = 0; j < faceCount; ++j) {
    if (j % 4 == 0) m_faceQuads.emplace_back();
    FaceQuad& q = m_faceQuads.back();
    const size_t l = j % 4;
    const FacePlane& plane = m_faces[faces[j]].plane;
    q.ax[l] = plane.a.x;
    q.ay[l] = plane.a.y;
    q.az[l] = plane.a.z;
    const bool filterable = keepsPrecision(plane.n.x) && keepsPrecision(plane.n.y) && keepsPrecision(plane.n.z);
    q.nx[l] = filterable ? float(plane.n.x) : NAN;
    q.ny[l] = filterable ? float(plane.n.y) : NAN;
    q.nz[l] = filterable ? float(plane.n.z) : NAN;
    q.face[l] = faces[j];
    q.first[l] = first[j];
    q.second[l] = second[j];
  }
  return leaf;
}

void SilhouetteMesh::setLane(WideNode& w, int i, uint32_t index, const std::vector<uint32_t>& leafOf) const {
  const Node& n = m_nodes[index];
  const Vec3d lo = toD(n.lo), hi = toD(n.hi), c = (lo + hi) * 0.5;
  const Vec3 cf{float(c.x), float(c.y), float(c.z)};
  // The float centre's rounding delta widens the box, and the offsets n . (v0 - centre) by |n . delta| <= |delta|_1.
  const Vec3d delta = absD(c - toD(cf)), half = (hi - lo) * 0.5 + delta;
  const double shift = delta.x + delta.y + delta.z;
  w.cx[i] = cf.x;
  w.cy[i] = cf.y;
  w.cz[i] = cf.z;
  w.hx[i] = std::nextafter(float(half.x), INFINITY);
  w.hy[i] = std::nextafter(float(half.y), INFINITY);
  w.hz[i] = std::nextafter(float(half.z), INFINITY);
  w.ax[i] = n.axis.x;
  w.ay[i] = n.axis.y;
  w.az[i] = n.axis.z;
  w.chord[i] = n.chord;
  w.offLo[i] = std::nextafter(float(double(n.offsetLo) - shift), -INFINITY);
  w.offHi[i] = std::nextafter(float(double(n.offsetHi) + shift), INFINITY);
  w.count[i] = n.count;
  w.child[i] = n.count > 0 ? leafOf[index] : 0;  // an inner lane's child is set by buildWide
  w.lanes |= 1u << i;
  if (n.skippable) w.skippable |= 1u << i;
  if (n.closed) w.closed |= 1u << i;
}

uint32_t SilhouetteMesh::buildWide(uint32_t index, const std::vector<uint32_t>& leafOf) {
  static_assert(sizeof(WideNode) % 64 == 0, "records are whole cache lines");
  // The lanes: the two children of `index`, then repeatedly the inner one of largest box area split into its two.
  uint32_t lanes[4] = {index + 1, m_nodes[index].first};
  int n = 2;
  while (n < 4) {
    int widest = -1;
    double widestArea = -1;
    for (int k = 0; k < n; ++k) {
      const Node& c = m_nodes[lanes[k]];
      const Vec3 d = c.hi - c.lo;
      const double area = double(d.x) * d.y + double(d.y) * d.z + double(d.z) * d.x;
      if (c.count == 0 && area > widestArea) widest = k, widestArea = area;
    }
    if (widest < 0) break;
    const uint32_t split = lanes[widest];
    lanes[widest] = split + 1;
    lanes[n++] = m_nodes[split].first;
  }
  const uint32_t self = uint32_t(m_wide.size());
  m_wide.emplace_back();
  for (int k = 0; k < n; ++k) setLane(m_wide[self], k, lanes[k], leafOf);
  for (int k = 0; k < n; ++k)
    if (m_nodes[lanes[k]].count == 0) {
      const uint32_t child = buildWide(lanes[k], leafOf);
      m_wide[self].child[k] = child;  // after the call: it may reallocate m_wide
    }
  return self;
}

void SilhouetteMesh::slotsBelow(const WideNode& w, int i, std::vector<uint32_t>& slots) const {
  if (w.count[i] > 0) {
    const Leaf& leaf = m_leaves[w.child[i]];
    for (uint32_t k = leaf.firstSlot; k < leaf.firstSlot + leaf.slotCount; ++k) slots.push_back(k);
    return;
  }
  const WideNode& child = m_wide[w.child[i]];
  for (int j = 0; j < 4; ++j)
    if (child.lanes >> j & 1) slotsBelow(child, j, slots);
}

bool SilhouetteMesh::laneBoundHolds(const NodeBound& b, const std::vector<uint32_t>& slots) const {
  for (const uint32_t k : slots) {
    const uint32_t begin = m_slots[k].firstFace, end = m_slots[k + 1].firstFace;
    if (b.skippable && m_edges->edges[m_order[k]].special) return false;  // a skippable lane holds no special edge
    for (uint32_t f = begin; f < end; ++f) {
      const Face& face = m_faces[m_slotFaces[f] >> 2];
      if (b.closed && !(*m_closedFaces)[face.triangle]) return false;  // a closed lane holds no face of an open part
      const auto& tri = m_mesh->triangles[face.triangle];
      for (const uint32_t v : tri) {  // the box holds the face
        const Vec3d p = toD(m_mesh->positions[v]) - toD(b.centre);
        if (std::fabs(p.x) > b.half.x || std::fabs(p.y) > b.half.y || std::fabs(p.z) > b.half.z) return false;
      }
      const Vec3 stored = storedNormal(*m_mesh, tri);
      const bool degenerate = stored.x == 0 && stored.y == 0 && stored.z == 0;
      if (b.skippable && degenerate) return false;
      if (b.chord < 0) continue;
      const Vec3d n = toD(stored);
      const double e = dot(n, toD(face.plane.a) - toD(b.centre));
      if (length(n - toD(b.axis)) > b.chord || e < b.offsetLo || e > b.offsetHi) return false;
    }
  }
  return true;
}

SilhouetteMesh::BoundCheck SilhouetteMesh::checkBounds() const {
  BoundCheck c;
  std::vector<uint32_t> slots;
  for (const WideNode& w : m_wide)
    for (int i = 0; i < 4; ++i) {
      if (!(w.lanes >> i & 1)) continue;
      slots.clear();
      slotsBelow(w, i, slots);
      c.failures += !laneBoundHolds(w.bound(i), slots);
      ++c.lanes;
      c.closedLanes += w.closed >> i & 1;
      if (w.chord[i] < 0) continue;
      ++c.facingBounds;
      c.merged += slots.size() > kExactFacingEdges && w.chord[i] < 1;
    }
  return c;
}

SilhouetteMesh::Drawing::Drawing(ConeBuffer& buffer_, const Vec3& apex_, Side side_, Counts& counts_,
                                 const std::function<void(uint32_t)>& onEdge_,
                                 const std::function<void(uint32_t)>& onFallback_)
    : buffer(buffer_), apex(apex_), side(side_), counts(counts_), onEdge(onEdge_), onFallback(onFallback_) {}

void SilhouetteMesh::visitEdge(uint32_t slot, bool inDepth, Drawing& d) const {
  constexpr uint32_t kDepth = ConeClipVolume::kNear | ConeClipVolume::kFar;
  int multiplicity = 0;
  for (uint32_t k = m_slots[slot].firstFace; k < m_slots[slot + 1].firstFace; ++k) {
    const uint32_t ref = m_slotFaces[k];
    const Face& face = m_faces[ref >> 2];
    const bool facing = face.plane.faces(d.apex);
    if (face.closed && facing) continue;  // the triangle path culls it too
    if (!inDepth) {
      const ConeClipVolume& clip = d.buffer.clipVolume();
      const ConeView& view = d.buffer.view();
      const auto& tri = m_mesh->triangles[face.triangle];
      const Vec3 &v0 = m_mesh->positions[tri[0]], &v1 = m_mesh->positions[tri[1]], &v2 = m_mesh->positions[tri[2]];
      const uint32_t c0 = clip.outcode(view.toLocal(v0)), c1 = clip.outcode(view.toLocal(v1)),
                     c2 = clip.outcode(view.toLocal(v2));
      if ((c0 | c1 | c2) & kDepth) {
        // Not wholly within the depth range: drawn as a triangle (by its owner edge only), unless wholly beyond a
        // clip plane (then it covers nothing; testing it here keeps the triangles drawn independent of the search).
        if ((ref & MeshEdges::kOwner) && !(c0 & c1 & c2)) {
          d.buffer.drawTriangle(v0, v1, v2);
          ++d.counts.fallbacks;
          if (d.onFallback) d.onFallback(face.triangle);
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
  drawEdge(slot, multiplicity, d);
}

void SilhouetteMesh::drawEdge(uint32_t slot, int multiplicity, Drawing& d) const {
  const Slot& s = m_slots[slot];
  __builtin_prefetch(&m_mesh->positions[s.a]);
  __builtin_prefetch(&m_mesh->positions[s.b]);
  if (d.pendingCount == Drawing::kPending) flushEdges(d);
  d.pending[d.pendingCount++] = {s.a, s.b, slot, multiplicity};
}

void SilhouetteMesh::flushEdges(Drawing& d) const {
  for (int k = 0; k < d.pendingCount; ++k) {
    const Drawing::Pending& p = d.pending[k];
    const Vec3 &a = m_mesh->positions[p.a], &b = m_mesh->positions[p.b];
    if (!d.buffer.addEdge(a, b, p.multiplicity, d.side.leftward, d.side.viaTop)) continue;
    ++d.counts.edges;
    if (d.onEdge) d.onEdge(m_order[p.slot]);
  }
  d.pendingCount = 0;
}

namespace {

/// Plane i of `buffer`'s clip volume (ConeClipVolume order) in world space.
WorldPlane worldPlane(const ConeBuffer& buffer, int i) {
  const ClipPlane& p = buffer.clipVolume().plane(i);
  const Vec3d n = buffer.view().dirToWorld({p.a, p.b, p.c});
  return {n, absD(n), p.d};
}

/// The planes of the region where a mesh's edges counted as `side` says can matter, in this order: near, far (when
/// finite), then the counted side's, the other side's, the escape plane (top or bottom) and the other one. Returns
/// their number.
int regionPlanes(const ConeBuffer& buffer, SilhouetteMesh::Side side, WorldPlane planes[kRegionPlanes]) {
  // Plane indices in ConeClipVolume order: near, far, right, left, top, bottom.
  int count = 0;
  for (const int i : {0, 1, side.leftward ? 3 : 2, side.leftward ? 2 : 3, side.viaTop ? 4 : 5, side.viaTop ? 5 : 4})
    if (i != 1 || std::isfinite(buffer.view().zFar())) planes[count++] = worldPlane(buffer, i);
  return count;
}

}  // namespace

SilhouetteMesh::Side SilhouetteMesh::side(const ConeBuffer& buffer) const {
  if (m_wide.empty()) return {};
  const Vec3d lo = toD(m_rootLo), hi = toD(m_rootHi);
  const Vec3d c = (lo + hi) * 0.5 - buffer.view().origin(), half = (hi - lo) * 0.5;
  const bool finiteFar = std::isfinite(buffer.view().zFar());
  WorldPlane planes[ConeClipVolume::kPlanes];
  for (int i = 0; i < ConeClipVolume::kPlanes; ++i) {
    planes[i] = worldPlane(buffer, i);
    if ((i != 1 || finiteFar) && !planes[i].reaches(c, half)) return {};
  }
  const auto less = [&](int i, int j) { return planes[i].beyond(c, half) <= planes[j].beyond(c, half); };
  return {true, !less(2, 3), less(4, 5)};
}

namespace {

using F4 = float __attribute__((vector_size(16)));
using I4 = int32_t __attribute__((vector_size(16)));

F4 load(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
I4 loadU(const uint32_t* p) {
  I4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
/// kLaneMask[bits]: all ones in the lanes whose bit is set.
constexpr I4 kLaneMask[16] = {
    {0, 0, 0, 0},    {-1, 0, 0, 0},    {0, -1, 0, 0},    {-1, -1, 0, 0},    {0, 0, -1, 0},    {-1, 0, -1, 0},
    {0, -1, -1, 0},  {-1, -1, -1, 0},  {0, 0, 0, -1},    {-1, 0, 0, -1},    {0, -1, 0, -1},   {-1, -1, 0, -1},
    {0, 0, -1, -1},  {-1, 0, -1, -1},  {0, -1, -1, -1},  {-1, -1, -1, -1}};
F4 splat(double x) {
  const float f = float(x);
  return F4{f, f, f, f};
}
F4 vabs(F4 v) { return (F4)((I4)v & 0x7fffffff); }
#if defined(__SSE__)
uint32_t laneBits(I4 m) { return uint32_t(_mm_movemask_ps(__m128(m))); }
F4 vsqrt(F4 v) { return _mm_sqrt_ps(v); }
#else
uint32_t laneBits(I4 m) { return (m[0] ? 1u : 0u) | (m[1] ? 2u : 0u) | (m[2] ? 4u : 0u) | (m[3] ? 8u : 0u); }
F4 vsqrt(F4 v) { return F4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])}; }
#endif

/// A plane n . (p - apex) + d >= 0 in float, broadcast to four lanes.
struct LanePlane {
  F4 nx, ny, nz, ax, ay, az, d, ad;
  LanePlane() = default;
  explicit LanePlane(const WorldPlane& p)
      : nx(splat(p.n.x)), ny(splat(p.n.y)), nz(splat(p.n.z)), ax(splat(p.absN.x)), ay(splat(p.absN.y)),
        az(splat(p.absN.z)), d(splat(p.d)), ad(splat(std::fabs(p.d))) {}
  /// The lanes whose box (centre r from the apex, |r| componentwise ar, half extent h) reaches the inside (the
  /// result), and those it lies wholly inside (`inside`), with a relative tolerance a hundred times float rounding
  /// (WorldPlane::reaches in double uses 1e-7) that errs towards reaching and against lying inside.
  I4 reaches(const F4 r[3], const F4 ar[3], const F4 h[3], I4& inside) const {
    const F4 reach = ax * h[0] + ay * h[1] + az * h[2];
    const F4 v = nx * r[0] + ny * r[1] + nz * r[2] + d;
    const F4 tol = 1e-5f * (ax * ar[0] + ay * ar[1] + az * ar[2] + reach + ad);
    inside = v - reach >= tol;
    return v + reach >= -tol;
  }
};

}  // namespace

/// The per-cone search's node tests for the four lanes of a WideNode at once, in float: the depth range (the box beyond
/// the near plane and before the far one), the facing bound and the region planes. The box and the facing bound are
/// taken about the lane's float centre (setLane), and every tolerance is far above float rounding and errs towards
/// visiting a node and towards "not within the depth range": a node is skipped only on a proof that it draws nothing,
/// so what is drawn is decided by the exact per-edge tests alone.
class SilhouetteMesh::LaneTests {
 public:
  LaneTests(const ConeBuffer& buffer, const Vec3& apex, Side side) {
    WorldPlane planes[kRegionPlanes];
    m_planeCount = regionPlanes(buffer, side, planes);
    for (int k = 0; k < m_planeCount; ++k) m_planes[k] = LanePlane(planes[k]);
    const ConeView& view = buffer.view();
    const Vec3d axis = view.dirToWorld({0, 0, 1}), &far = view.farNormalWorld();
    m_axis = {splat(axis.x), splat(axis.y), splat(axis.z)};
    m_oblique = view.hasObliqueFar();
    m_far = {splat(far.x), splat(far.y), splat(far.z)};
    m_zNear = splat(view.zNear());
    m_zFar = splat(m_oblique ? INFINITY : view.zFar());  // an oblique far plane replaces z = zFar
    m_farOffset = splat(view.farOffset());
    m_apex = {splat(apex.x), splat(apex.y), splat(apex.z)};
  }

  /// What a node's test proved, handed with its child record down the walk so that the descendants skip those
  /// tests: bit k (k < kRegionPlanes) its box lies wholly inside region plane k, kInDepth its faces lie within the
  /// depth range. A descendant's box and faces are among the node's, so both proofs hold for it, and a descendant
  /// takes the proved results instead of testing again.
  static constexpr uint32_t kInDepth = 1u << kRegionPlanes;

  /// The lanes of `w` the search must enter, given what its ancestors proved (`known`, as above); proved[i] gets
  /// what lane i's descendants inherit.
  [[gnu::always_inline]] uint32_t passing(const WideNode& w, uint32_t known, uint32_t proved[4]) const {
    const F4 h[3] = {load(w.hx), load(w.hy), load(w.hz)};
    const F4 r[3] = {load(w.cx) - m_apex[0], load(w.cy) - m_apex[1], load(w.cz) - m_apex[2]};
    const F4 ar[3] = {vabs(r[0]), vabs(r[1]), vabs(r[2])};
    const uint32_t inDepth = (known & kInDepth) ? 0xfu : laneBits(depth(r, ar, h));
    // A face with stored unit normal n and vertex v0 faces the apex x when n . (x - v0) > 0. With x - centre = -r,
    // n . (x - v0) = n . (-r) - e, e = n . (v0 - centre) in [offLo, offHi], and n . (-r) within chord |r| of
    // axis . (-r). The tolerance covers the stored normals' error against the exact winding normal (below 1e-6 rad
    // for the faces of skippable nodes) times |x - v0| <= |r| + |half|, with a wide margin.
    const F4 L = vsqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const F4 s = -(load(w.ax) * r[0] + load(w.ay) * r[1] + load(w.az) * r[2]);
    const F4 chord = load(w.chord), spread = chord * L, tol = 2e-5f * (L + h[0] + h[1] + h[2]);
    const I4 bounded = chord >= 0;
    const uint32_t up = laneBits(bounded & (s - spread - load(w.offHi) > tol));
    const uint32_t down = laneBits(bounded & (s + spread - load(w.offLo) < -tol));
    // Faces towards the apex in closed parts are culled wherever they lie; otherwise uniform facing proves that no
    // edge is drawn only inside the depth range (outside it, faces are drawn as fallback triangles).
    const uint32_t skip = w.skippable & ((up & w.closed) | ((up | down) & inDepth));
    const uint32_t pass = w.lanes & ~skip;
    for (int i = 0; i < 4; ++i) proved[i] = known | ((inDepth >> i & 1) ? kInDepth : 0);
    if (!pass) return 0;
    uint32_t reach[kRegionPlanes], in[kRegionPlanes];
    for (int k = 0; k < m_planeCount; ++k) {
      if (known >> k & 1) {
        reach[k] = in[k] = 0xfu;
        continue;
      }
      I4 inside;
      reach[k] = laneBits(m_planes[k].reaches(r, ar, h, inside));
      in[k] = laneBits(inside);
      for (int i = 0; i < 4; ++i) proved[i] |= (in[k] >> i & 1) << k;
    }
    // Every plane at once: the vector tests cost less than the branches that would skip some.
    return regionMatters(pass, m_planeCount, reach, in);
  }

 private:
  static F4 dot3(const std::array<F4, 3>& n, const F4 v[3]) { return n[0] * v[0] + n[1] * v[1] + n[2] * v[2]; }
  static F4 absDot3(const std::array<F4, 3>& n, const F4 v[3]) {
    return vabs(n[0]) * v[0] + vabs(n[1]) * v[1] + vabs(n[2]) * v[2];
  }
  /// The lanes whose box lies within the depth range. The tolerances scale with |axis| . |r|, not |axis . r|: the
  /// rounding of r and of the dot product does, and a box far to the side of the axis has a small axis . r.
  I4 depth(const F4 r[3], const F4 ar[3], const F4 h[3]) const {
    const F4 zc = dot3(m_axis, r), ze = absDot3(m_axis, h), ztol = 1e-5f * (absDot3(m_axis, ar) + ze);
    I4 in = (zc - ze > m_zNear + ztol) & (zc + ze < m_zFar - ztol);
    if (m_oblique) {
      const F4 fc = dot3(m_far, r), fe = absDot3(m_far, h);
      in &= fc + fe < m_farOffset - 1e-5f * (absDot3(m_far, ar) + fe);
    }
    return in;
  }

  int m_planeCount = 0;
  LanePlane m_planes[kRegionPlanes];
  std::array<F4, 3> m_axis, m_far, m_apex;
  bool m_oblique = false;
  F4 m_zNear, m_zFar, m_farOffset;
};

void SilhouetteMesh::leafFacing(const Leaf& leaf, const Vec3& x, bool filter, uint32_t& first, uint32_t& second) const {
  // The filter: with r = x - a and the products in float, |F - n . (x - a)| stays below 5 float roundings of
  // S = |n| . |r| (componentwise), and the double FacePlane::faces lies within 3 double roundings of n . (x - a);
  // so where |F| exceeds kFilter S (about 6.7 times 5 roundings) plus a floor for underflowing products, the float
  // sign is the double test's sign. Under flush-to-zero a component of r below the smallest normal float could be
  // lost: the caller then passes filter = false and every face takes the double test.
  constexpr float kFilter = 2e-6f, kFloor = 1e-30f;
  const F4 x4[3] = {splat(x.x), splat(x.y), splat(x.z)};
  const Vec3d xd = toD(x);
  I4 a4{0, 0, 0, 0}, b4{0, 0, 0, 0};
  const FaceQuad* quads = m_faceQuads.data() + leaf.firstQuad;
  for (uint32_t j = 0; j < leaf.faceCount; j += 4) {
    const FaceQuad& q = quads[j / 4];
    const F4 rx = x4[0] - load(q.ax), ry = x4[1] - load(q.ay), rz = x4[2] - load(q.az);
    const F4 nx = load(q.nx), ny = load(q.ny), nz = load(q.nz);
    const F4 f = nx * rx + ny * ry + nz * rz;
    const F4 bound = kFilter * (vabs(nx) * vabs(rx) + vabs(ny) * vabs(ry) + vabs(nz) * vabs(rz)) + kFloor;
    const uint32_t valid = leaf.faceCount - j >= 4 ? 0xfu : (1u << (leaf.faceCount - j)) - 1;
    uint32_t facing = filter ? laneBits(f > bound) & valid : 0;
    uint32_t unsure = filter ? ~(facing | laneBits(f < -bound)) & valid : valid;
    for (; unsure; unsure &= unsure - 1) {
      const int l = __builtin_ctz(unsure);
      if (m_faces[q.face[l]].plane.faces(xd)) facing |= 1u << l;
    }
    const I4 m = kLaneMask[facing];
    a4 |= loadU(q.first) & m;
    b4 |= loadU(q.second) & m;
  }
  first = uint32_t(a4[0] | a4[1] | a4[2] | a4[3]);
  second = uint32_t(b4[0] | b4[1] | b4[2] | b4[3]);
}

void SilhouetteMesh::visitLeaf(const Leaf& leaf, bool inDepth, bool filter, Drawing& d) const {
  if (!inDepth) {
    for (uint32_t k = leaf.firstSlot; k < leaf.firstSlot + leaf.slotCount; ++k) visitEdge(k, false, d);
    return;
  }
  uint32_t first = 0, second = 0;
  leafFacing(leaf, d.apex, filter, first, second);
  // visitEdge's count within the depth range, for a simple edge (faces of signs s and -s): faces on one side cancel;
  // otherwise only the face away from the apex counts in a closed part (s when it is the first), and in an open one
  // the face towards the apex counts reversed too (2 s).
  for (uint32_t todo = (first ^ second) | leaf.general; todo; todo &= todo - 1) {
    const int k = __builtin_ctz(todo);
    const uint32_t slot = leaf.firstSlot + uint32_t(k);
    if (leaf.general >> k & 1) {
      visitEdge(slot, true, d);
      continue;
    }
    const int sign = (leaf.reversed >> k & 1) ? -1 : 1, scale = (leaf.open >> k & 1) ? 2 : 1;
    drawEdge(slot, ((first >> k & 1) ? -sign : sign) * scale, d);
  }
}

void SilhouetteMesh::draw(ConeBuffer& buffer, const Vec3& apex, Counts& counts, bool bruteForce,
                          const std::function<void(uint32_t)>& onEdge,
                          const std::function<void(uint32_t)>& onFallback) const {
  const Side s = side(buffer);
  if (!s.covers) return;
  Drawing d(buffer, apex, s, counts, onEdge, onFallback);
  if (bruteForce) {
    for (uint32_t slot = 0; slot < m_order.size(); ++slot) visitEdge(slot, false, d);
    flushEdges(d);
    return;
  }
  const LaneTests tests(buffer, apex, s);
  // The float facing filter's error bound holds only with gradual underflow (leafFacing).
  const bool filter = gradualUnderflow();
  struct Entry {
    uint32_t node, known;
  };
  Entry stack[kSearchStack];
  int sp = 0;
  stack[sp++] = {0, 0};
  while (sp > 0) {
    const Entry e = stack[--sp];
    const WideNode& w = m_wide[e.node];
    uint32_t proved[4];
    const uint32_t pass = tests.passing(w, e.known, proved);
    for (int i = 0; i < 4; ++i) {
      if (!(pass >> i & 1)) continue;
      if (w.count[i] == 0)
        stack[sp++] = {w.child[i], proved[i]};
      else
        visitLeaf(m_leaves[w.child[i]], (proved[i] & LaneTests::kInDepth) != 0, filter, d);
    }
  }
  flushEdges(d);
}

}  // namespace ct
