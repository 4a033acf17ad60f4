// Neighbouring shadow cones sharing one silhouette search (docs/cone-tracing.md §4c): one walk of a
// SilhouetteMesh's hierarchy for every apex in a small box, with its tests widened to the box and to the spread of
// the cones' frames, leaves a flat list of candidate edges; each cone then runs only the exact per-edge tests on it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "accel/silhouette.h"

namespace ct {

/// The candidate edges of one mesh for the cones whose apex lies in an axis-aligned box and whose region planes
/// (regionPlanes) lie within a set distance of those of the cone that built it. Every edge and fallback triangle
/// that SilhouetteMesh::draw draws for such a cone is among the candidates, so draw() here draws exactly the same
/// (a buffer bit for bit equal, the same counts).
class SilhouetteGroup {
 public:
  /// Prepares the group of `buffer`'s cone (apex `apex`, counted as `side` says, which covers): the apex box is the
  /// cell of side `cell` (a power of two) of the world grid that holds the apex.
  void build(const SilhouetteMesh& mesh, const ConeBuffer& buffer, SilhouetteMesh::Side side, const Vec3& apex,
             double cell);
  /// True when the cone of `buffer` (apex `apex`, counted as `side` says) is one of this group's.
  bool serves(const SilhouetteMesh& mesh, const ConeBuffer& buffer, SilhouetteMesh::Side side, const Vec3& apex) const;
  /// SilhouetteMesh::draw for a cone the group serves.
  void draw(ConeBuffer& buffer, const Vec3& apex, SilhouetteMesh::Counts& counts,
            const std::function<void(uint32_t)>& onEdge = {},
            const std::function<void(uint32_t)>& onFallback = {}) const;
  size_t candidates() const { return m_simple.size() + m_general.size(); }

 private:
  /// An edge of one or two faces lying within every served cone's depth range: its slot and the FacePlanes inline
  /// (the vertex in double, exactly FacePlane::faces' arithmetic), with each face's count as a back face (0 for an
  /// absent second face).
  struct SimpleEdge {
    Vec3d n[2], a[2];
    uint32_t slot;
    int32_t sign[2];
  };
  /// A box of the mesh relative to the apex box: p - x for p in it and x in the apex box ranges over r +- h, and
  /// |p - x| <= reach.
  struct Box {
    Vec3d r, h, half;
    double reach;
  };
  Box relative(const Vec3d& centre, const Vec3d& half) const;
  /// Bounds of plane k's value n . (p - x) + d over the points p of a box and every served cone (apex x in the
  /// apex box, its plane within the slack of the nominal one), and a tolerance for them.
  double planeMax(int k, const Box& b) const;
  double planeMin(int k, const Box& b) const;
  double margin(int k, const Box& b) const;
  /// Like SilhouetteMesh::uniformFacing, for every apex of the box.
  int uniformFacing(const SilhouetteMesh::NodeBound& node, const Box& b) const;
  /// Every face of the box lies within the depth range of every served cone.
  bool inDepth(const Box& b) const;
  /// Adds the edge of `slot` unless its faces provably cancel for every apex of the box.
  void addCandidate(uint32_t slot, bool inDepth);
  /// The per-cone tests of a leaf holding candidates (SilhouetteMesh::boxInDepth, uniformFacing and the region
  /// planes, in double), for the cone of `view` (apex `apex`, its region planes `planes`): false when they prove it
  /// draws nothing; inDepth as they find it.
  bool leafMatters(const SilhouetteMesh::NodeBound& node, const Vec3d& apex, const ConeView& view,
                   const WorldPlane* planes, bool& inDepth) const;
  /// The walk's tests of a node for every served cone: false when no served cone's search would enter it; depth:
  /// it lies within every served cone's depth range.
  bool reaches(const SilhouetteMesh::NodeBound& node, bool& depth) const;
  void collect();

  const SilhouetteMesh* m_mesh = nullptr;
  Vec3d m_lo, m_hi, m_centre, m_half;  ///< the apex box
  SilhouetteMesh::Side m_side;
  int m_planeCount = 0;
  bool m_hasFar = false;
  std::array<WorldPlane, kRegionPlanes> m_planes;  ///< the building cone's region planes
  std::array<double, kRegionPlanes> m_normLength;  ///< |n| of each
  double m_normalSlack = 0;                        ///< bound on |n - n0| of a served cone's plane normals
  std::array<double, kRegionPlanes> m_offsetSlack; ///< bound on |d - d0| per plane
  std::vector<SimpleEdge> m_simple;
  std::vector<uint32_t> m_general;  ///< other candidate slots, drawn by SilhouetteMesh::visitEdge
  /// A leaf holding candidates: its bound and its first candidates in m_simple and m_general (they run to the next
  /// leaf's).
  struct CandidateLeaf {
    SilhouetteMesh::NodeBound bound;
    uint32_t simple, general;
  };
  std::vector<CandidateLeaf> m_leaves;
};

/// A thread's groups for one mesh, reused by consecutive cones (the pixels of a tile): the last few groups are
/// kept, the least recently used replaced. Groups serve only while consecutive apexes lie closer than the mesh's
/// mean edge length (measured: farther apart, the band of edges that may be a silhouette from somewhere in a cell
/// holds more edges than the per-cone searches visit); otherwise each cone runs SilhouetteMesh::draw. The cell is
/// about eight apex spacings wide, rounded to a power of two so that neighbouring cones pick the same grid.
class SilhouetteGroups {
 public:
  explicit SilhouetteGroups(const SilhouetteMesh& mesh) : m_mesh(&mesh) {}
  const SilhouetteMesh& mesh() const { return *m_mesh; }
  /// SilhouetteMesh::draw, from a group that serves the cone (built when none does).
  void draw(ConeBuffer& buffer, const Vec3& apex, SilhouetteMesh::Counts& counts);

  struct Stats {
    uint64_t cones = 0, builds = 0, candidates = 0;  ///< cones drawn, groups built, candidates of those groups
  };
  const Stats& stats() const { return m_stats; }

 private:
  static constexpr int kGroups = 32;
  const SilhouetteMesh* m_mesh;
  std::array<SilhouetteGroup, kGroups> m_groups;
  std::array<uint64_t, kGroups> m_lastUse{};  ///< 0: never built
  uint64_t m_clock = 0;
  Vec3 m_previous{0, 0, 0};  ///< the last cone's apex
  double m_spacing = 0;      ///< running mean distance between consecutive apexes
  Stats m_stats;
};

}  // namespace ct
