#include "accel/silhouette_group.h"

#include <algorithm>
#include <cmath>

#include "cone/cone_buffer.h"

namespace ct {
namespace {

/// The largest apex cell's side as a fraction of the light's radius (the cone's width at its far end, h tMax; for a
/// light at infinity, of the mesh's box diagonal): beyond it the cones' frames turn too far across a cell
/// (docs/cone-tracing.md §4c for the measured alternatives).
constexpr double kCellFraction = 1.0 / 8;
/// Allowed change of the region planes' normals across a group, in units of the apex box's diameter over its
/// distance to the far plane; a cone beyond it builds its own group (the tests widened by it stay exact).
constexpr double kFrameSlack = 1;
/// Groups serve a mesh while consecutive apexes lie closer than this many of its mean edge lengths (farther apart,
/// the silhouettes of neighbouring cones share too few edges), in cells of about this many apex spacings.
constexpr double kGroupSpacing = 1;
constexpr double kCellSpacings = 8;

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3d absD(const Vec3d& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }

}  // namespace

void SilhouetteGroup::build(const SilhouetteMesh& mesh, const ConeBuffer& buffer, SilhouetteMesh::Side side,
                            const Vec3& apex, double cell) {
  m_mesh = &mesh;
  m_side = side;
  const Vec3d x = toD(apex);
  m_lo = {std::floor(x.x / cell) * cell, std::floor(x.y / cell) * cell, std::floor(x.z / cell) * cell};
  m_hi = m_lo + Vec3d{cell, cell, cell};
  m_centre = (m_lo + m_hi) * 0.5;
  m_half = (m_hi - m_lo) * 0.5;
  WorldPlane planes[kRegionPlanes];
  m_planeCount = regionPlanes(buffer, side, planes);
  m_hasFar = std::isfinite(buffer.view().zFar());
  std::copy(planes, planes + m_planeCount, m_planes.begin());
  for (int k = 0; k < m_planeCount; ++k) m_normLength[k] = length(m_planes[k].n);
  // How far the frame of a cone from elsewhere in the box may turn: its axis by about the box's diameter over the
  // distance, its side vectors and guard slope with it.
  const ConeView& view = buffer.view();
  const double diameter = 2 * length(m_half), zFar = view.zFar();
  const double g = 2 * view.spread() * (0.5 + ConeBuffer::kGuardPixels / view.resolution());
  m_normalSlack = std::isfinite(zFar) && zFar > 2 * diameter ? kFrameSlack * (1 + g) * diameter / (zFar - diameter)
                                                             : 1e-12;
  for (int k = 0; k < m_planeCount; ++k) m_offsetSlack[k] = 0;
  m_offsetSlack[0] = view.zNear();  // zNear within [0, 2 zNear]
  if (std::isfinite(zFar)) m_offsetSlack[1] = 2 * diameter + 1e-6 * zFar;
  collect();
}

bool SilhouetteGroup::serves(const SilhouetteMesh& mesh, const ConeBuffer& buffer, SilhouetteMesh::Side side,
                             const Vec3& apex) const {
  if (m_mesh != &mesh || side != m_side) return false;
  if (apex.x < m_lo.x || apex.y < m_lo.y || apex.z < m_lo.z || apex.x > m_hi.x || apex.y > m_hi.y || apex.z > m_hi.z)
    return false;
  WorldPlane planes[kRegionPlanes];
  if (regionPlanes(buffer, side, planes) != m_planeCount) return false;
  for (int k = 0; k < m_planeCount; ++k)
    if (length(planes[k].n - m_planes[k].n) > m_normalSlack || std::fabs(planes[k].d - m_planes[k].d) > m_offsetSlack[k])
      return false;
  return true;
}

SilhouetteGroup::Box SilhouetteGroup::relative(const Vec3d& c, const Vec3d& half) const {
  Box b;
  b.r = c - m_centre;
  b.h = half + m_half;
  b.reach = length(b.r) + length(b.h);
  b.half = half;
  return b;
}

// For p in the box and x in the apex box, p - x ranges over b.r +- b.h; with the served plane n = n0 + dn
// (|dn| <= slack), d = d0 + dd, the value n0 . (p - x) + dn . (p - x) + d is bounded by the nominal plane over that
// box plus slack |p - x| <= slack b.reach and the offset slack.
double SilhouetteGroup::planeMax(int k, const Box& b) const {
  const WorldPlane& pl = m_planes[k];
  return dot(pl.n, b.r) + dot(pl.absN, b.h) + m_normalSlack * b.reach + pl.d + m_offsetSlack[k];
}

double SilhouetteGroup::planeMin(int k, const Box& b) const {
  const WorldPlane& pl = m_planes[k];
  return dot(pl.n, b.r) - dot(pl.absN, b.h) - m_normalSlack * b.reach + pl.d - m_offsetSlack[k];
}

double SilhouetteGroup::margin(int k, const Box& b) const {
  // Far above the rounding of the per-cone plane values (local coordinates in double).
  return 1e-7 * (b.reach * (1 + m_normLength[k]) + std::fabs(m_planes[k].d) + m_offsetSlack[k]);
}

bool SilhouetteGroup::inDepth(const Box& b) const {
  // Plane 0 is the near plane, plane 1 the far one when there is one.
  for (int k = 0; k < (m_hasFar ? 2 : 1); ++k)
    if (planeMin(k, b) <= margin(k, b)) return false;
  return true;
}

int SilhouetteGroup::uniformFacing(const SilhouetteMesh::NodeBound& node, const Box& b) const {
  if (node.chord < 0) return 0;
  // SilhouetteMesh::uniformFacing with r = x - centre ranging over -b.r +- m_half: a . r within |a| . m_half of
  // its value at the apex box's centre, and |r| <= |b.r| + |m_half| <= b.reach (which also bounds |half|).
  const Vec3d axis = toD(node.axis);
  const double s = -dot(axis, b.r), reach = dot(absD(axis), m_half) + node.chord * b.reach;
  const double tol = 2e-5 * b.reach;
  if (s - reach - node.offsetHi > tol) return 1;
  return s + reach - node.offsetLo < -tol ? -1 : 0;
}

void SilhouetteGroup::addCandidate(uint32_t slot, bool inDepth) {
  const SilhouetteMesh& m = *m_mesh;
  const uint32_t first = m.m_slots[slot].firstFace, end = m.m_slots[slot + 1].firstFace;
  if (!inDepth || end - first > 2) {
    m_general.push_back(slot);
    return;
  }
  SimpleEdge e{};
  e.slot = slot;
  int facing[2] = {-1, -1};  // +1 / -1: the face faces / does not face every apex of the box; 0: not known
  for (uint32_t f = 0; f < end - first; ++f) {
    const uint32_t ref = m.m_slotFaces[first + f];
    const FacePlane& plane = m.m_faces[ref >> 2].plane;
    e.n[f] = plane.n;
    e.a[f] = toD(plane.a);
    e.sign[f] = (ref & MeshEdges::kReversed) ? -1 : 1;
    const Vec3d r = m_centre - e.a[f], absN = absD(plane.n);
    const double value = dot(plane.n, r), reach = dot(absN, m_half);
    // |n| |x - a| <= the sum of |n_i| times the sum of |r_i| + half_i.
    const double tol = 1e-12 * (absN.x + absN.y + absN.z) * (std::fabs(r.x) + std::fabs(r.y) + std::fabs(r.z) + 3 * m_half.x);
    facing[f] = value - reach > tol ? 1 : (value + reach < -tol ? -1 : 0);
  }
  // Both facings fixed over the box: the edge's count is the same for every served cone; 0 is never drawn.
  if (facing[0] != 0 && facing[1] != 0) {
    int multiplicity = 0;
    for (int f = 0; f < 2; ++f)
      if (!(m.m_closed && facing[f] > 0)) multiplicity += facing[f] > 0 ? -e.sign[f] : e.sign[f];  // absent: 0
    if (multiplicity == 0) return;
  }
  m_simple.push_back(e);
}

void SilhouetteGroup::collect() {
  m_leaves.clear();
  m_simple.clear();
  m_general.clear();
  const SilhouetteMesh& m = *m_mesh;
  if (m.m_wide.empty()) return;
  uint32_t stack[SilhouetteMesh::kSearchStack];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const SilhouetteMesh::WideNode& w = m.m_wide[stack[--sp]];
    for (int i = 0; i < 4; ++i) {
      if (!(w.lanes >> i & 1)) continue;
      const SilhouetteMesh::NodeBound bound = w.bound(i);
      bool depth = false;
      if (!reaches(bound, depth)) continue;
      if (w.count[i] == 0) {
        stack[sp++] = w.child[i];
        continue;
      }
      const SilhouetteMesh::Leaf& leaf = m.m_leaves[w.child[i]];
      const CandidateLeaf entry{bound, uint32_t(m_simple.size()), uint32_t(m_general.size())};
      for (uint32_t k = leaf.firstSlot; k < leaf.firstSlot + leaf.slotCount; ++k) addCandidate(k, depth);
      if (m_simple.size() > entry.simple || m_general.size() > entry.general) m_leaves.push_back(entry);
    }
  }
}

bool SilhouetteGroup::reaches(const SilhouetteMesh::NodeBound& node, bool& depth) const {
  const Box b = relative(toD(node.centre), toD(node.half));
  depth = inDepth(b);
  // The per-cone search's skips, proved for every served cone at once (see SilhouetteMesh::draw).
  if (node.skippable) {
    const int facing = uniformFacing(node, b);
    if ((facing > 0 && m_mesh->m_closed) || (facing != 0 && depth)) return false;
  }
  // The per-cone region test, for every served cone at once: a plane is reached when some served cone may reach it,
  // and lain inside only when every served cone's is.
  return regionMatters(
             1u, m_planeCount, [&](int k) { return planeMax(k, b) >= -margin(k, b) ? 1u : 0u; },
             [&](int k) { return planeMin(k, b) > margin(k, b) ? 1u : 0u; }) != 0;
}

bool SilhouetteGroup::leafMatters(const SilhouetteMesh::NodeBound& node, const Vec3d& apex, const ConeView& view,
                                  const WorldPlane* planes, bool& inDepth) const {
  // SilhouetteMesh::draw's node tests for this cone: the group only spares it the walk down to the leaf.
  const Vec3d axis = view.dirToWorld({0, 0, 1});
  const Vec3d c = toD(node.centre) - apex, half = toD(node.half);
  inDepth = SilhouetteMesh::boxInDepth(c, half, axis, absD(axis), view);
  if (node.skippable) {
    const int facing = SilhouetteMesh::uniformFacing(node, c, half);
    if ((facing > 0 && m_mesh->m_closed) || (facing != 0 && inDepth)) return false;
  }
  return regionMatters(
             1u, m_planeCount, [&](int k) { return planes[k].reaches(c, half) ? 1u : 0u; },
             [&](int k) { return planes[k].contains(c, half) ? 1u : 0u; }) != 0;
}

void SilhouetteGroup::draw(ConeBuffer& buffer, const Vec3& apex, SilhouetteMesh::Counts& counts,
                           const std::function<void(uint32_t)>& onEdge,
                           const std::function<void(uint32_t)>& onFallback) const {
  const SilhouetteMesh& m = *m_mesh;
  const bool closed = m.m_closed;
  const Vec3d x = toD(apex);
  SilhouetteMesh::Drawing d(buffer, apex, m_side, counts, onEdge, onFallback);
  WorldPlane planes[kRegionPlanes];
  regionPlanes(buffer, m_side, planes);
  for (size_t l = 0; l < m_leaves.size(); ++l) {
    const CandidateLeaf& leaf = m_leaves[l];
    const uint32_t simpleEnd = l + 1 < m_leaves.size() ? m_leaves[l + 1].simple : uint32_t(m_simple.size());
    const uint32_t generalEnd = l + 1 < m_leaves.size() ? m_leaves[l + 1].general : uint32_t(m_general.size());
    bool depth;
    if (!leafMatters(leaf.bound, x, buffer.view(), planes, depth)) continue;
    for (uint32_t k = leaf.simple; k < simpleEnd; ++k) {
      const SimpleEdge& e = m_simple[k];
      int multiplicity = 0;
      for (int f = 0; f < 2; ++f) {
        const bool facing = dot(e.n[f], x - e.a[f]) > 0;  // FacePlane::faces
        if (!(closed && facing)) multiplicity += facing ? -e.sign[f] : e.sign[f];
      }
      if (multiplicity != 0) m.drawEdge(e.slot, multiplicity, d);
    }
    for (uint32_t k = leaf.general; k < generalEnd; ++k)
      m.visitEdge(m_general[k], depth, d);
  }
  m.flushEdges(d);
}

void SilhouetteGroups::draw(ConeBuffer& buffer, const Vec3& apex, SilhouetteMesh::Counts& counts) {
  // The spacing of consecutive apexes (neighbouring pixels), a running mean that ignores the jumps between rows
  // and tiles.
  const double step = length(toD(apex) - toD(m_previous));
  m_previous = apex;
  m_spacing = m_spacing == 0 ? step : m_spacing + 0.05 * (std::min(step, 4 * m_spacing) - m_spacing);
  if (!(m_spacing < kGroupSpacing * m_mesh->meanEdgeLength())) {
    m_mesh->draw(buffer, apex, counts);
    return;
  }
  const SilhouetteMesh::Side side = m_mesh->side(buffer);
  if (!side.covers) return;
  ++m_stats.cones;
  ++m_clock;
  int use = -1, oldest = 0;
  for (int k = 0; k < kGroups && use < 0; ++k) {
    if (m_lastUse[k] && m_groups[k].serves(*m_mesh, buffer, side, apex)) use = k;
    if (m_lastUse[k] < m_lastUse[oldest]) oldest = k;
  }
  if (use < 0) {
    use = oldest;
    const ConeView& view = buffer.view();
    const double scale = std::isfinite(view.zFar()) ? view.spread() * view.zFar() : double(length(m_mesh->diagonal()));
    const double width = std::min(kCellSpacings * m_spacing, kCellFraction * scale);
    const double cell = std::exp2(std::round(std::log2(std::max(width, 1e-30))));
    m_groups[use].build(*m_mesh, buffer, side, apex, cell);
    ++m_stats.builds;
    m_stats.candidates += m_groups[use].candidates();
  }
  m_lastUse[use] = m_clock;
  m_groups[use].draw(buffer, apex, counts);
}

}  // namespace ct
