// The silhouette-edge cone buffer (issue 9) against the triangle path it replaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "accel/silhouette.h"
#include "cap_reference.h"
#include "cone/cone_buffer.h"
#include "core/rng.h"
#include "scene/mesh_topology.h"
#include "scene/procedural.h"
#include "shapes/shape.h"

using namespace ct;
using namespace ct::test;

namespace {

/// The triangle path of the shadow cones: every triangle, less those facing the apex in closed, oriented parts.
void drawTriangles(ConeBuffer& buf, const Mesh& m, const Vec3& apex) {
  const std::vector<uint8_t> closed = MeshTopology(m).closedFaces();
  for (size_t k = 0; k < m.triangles.size(); ++k) {
    const auto& t = m.triangles[k];
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    if (closed[k] && facesPoint(a, b, c, apex)) continue;
    buf.drawTriangle(a, b, c);
  }
}

/// Light pixels of `tri` and `sil` that differ.
int differingPixels(const ConeBuffer& tri, const ConeBuffer& sil) {
  int d = 0;
  for (int j = 0; j < tri.resolution(); ++j)
    for (int i = tri.discBegin(j); i < tri.discEnd(j); ++i) d += tri.isCovered(i, j) != sil.isCovered(i, j);
  return d;
}

struct Comparison {
  int mismatches = 0, covered = 0, partial = 0;
  uint64_t edges = 0, fallbacks = 0;
};

/// Draws `meshes` into one buffer by triangles and into another by silhouettes, for `cone`; adds the differing
/// light pixels, covered pixels and counts to `out`.
void compare(const std::vector<const SilhouetteMesh*>& meshes, const Cone& cone, int n, Comparison& out,
             bool bruteForce = false) {
  ConeBuffer tri(n), sil(n);
  tri.reset(cone);
  sil.reset(cone);
  SilhouetteMesh::Counts counts;
  for (const SilhouetteMesh* m : meshes) {
    drawTriangles(tri, m->mesh(), cone.origin);
    m->draw(sil, cone.origin, counts, bruteForce);
  }
  sil.fillEdges();
  out.mismatches += differingPixels(tri, sil);
  out.covered += tri.coveredPixels();
  out.partial += !tri.isEmpty() && !tri.isFull();
  out.edges += counts.edges;
  out.fallbacks += counts.fallbacks;
}

/// An open n x n grid of quads (two triangles each) over [-1, 1]^2 at height y, facing +y.
Mesh plate(int n, float y) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back({2.0f * i / n - 1, y, 2.0f * j / n - 1});
  const auto at = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
      m.triangles.push_back({at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  return m;
}

Vec3 randomDirection(Rng& rng) {
  for (;;) {
    const Vec3 v{2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1};
    const float l = length(v);
    if (l > 0.1f && l <= 1) return v / l;
  }
}

/// Light placement for coneTowards, in units of the mesh radius r.
struct LightPlacement {
  float beyondMin = 3, beyondMax = 6;  ///< distance of the light's centre beyond the apex's distance to the mesh
  float radiusMin = 0.2f, radiusMax = 1.2f;
};

/// A shadow cone from a random apex at distance [dMin, dMax] * r from the mesh centre towards a light whose
/// direction is near the mesh's outline as seen from the apex, so the mesh covers the light in part, fully or
/// not at all.
Cone coneTowards(Rng& rng, const Vec3& centre, float r, float dMin, float dMax, const LightPlacement& lp = {}) {
  const float d = r * (dMin + (dMax - dMin) * rng.nextFloat());
  const Vec3 apex = centre + randomDirection(rng) * d;
  const Vec3 toC = d > 0 ? (centre - apex) / d : randomDirection(rng);
  const Vec3 perp = normalize(cross(toC, randomDirection(rng)));
  const float outline = d > r ? std::asin(r / d) : 0.5f * kPi;
  const float angle = outline * (0.5f + rng.nextFloat());
  const Vec3 dir = toC * std::cos(angle) + perp * std::sin(angle);
  const float D = d + r * (lp.beyondMin + (lp.beyondMax - lp.beyondMin) * rng.nextFloat());
  const float R = r * (lp.radiusMin + (lp.radiusMax - lp.radiusMin) * rng.nextFloat());
  if (D <= R * 1.01f) return coneTowards(rng, centre, r, dMin, dMax, lp);
  Cone k = Cone::toSphere(apex, apex + dir * D, R);
  k.tMin = 1e-4f;
  return k;
}

}  // namespace

namespace {

/// Adds the edges of the triangles `tris` to `sil`, counted as `way` says (bit 0: leftward, bit 1: via the top),
/// each triangle facing the apex reversed, so that all count with the back faces' orientation.
void addTriangleEdges(ConeBuffer& sil, const std::vector<std::array<Vec3, 3>>& tris, const Vec3& apex, int way) {
  for (const auto& [a, b, c] : tris) {
    const int sign = facesPoint(a, b, c, apex) ? -1 : 1;
    for (const auto& [p, q] : {std::pair{a, b}, {b, c}, {c, a}}) sil.addEdge(p, q, sign, way & 1, way & 2);
  }
}

}  // namespace

// A silhouette mesh over a shared topology reads its very edges, and draws what one building its own draws.
TEST(Silhouettes, SharedTopologyDrawsWhatItsOwnDraws) {
  const Mesh ico = makeBumpySphere({0, 0, 0}, 1, 4, 0.2f, 3);
  const MeshTopology topology(ico);
  const SilhouetteMesh shared(topology), own(ico);
  EXPECT_EQ(&shared.edges(), &topology.edges());
  EXPECT_NE(&own.edges(), &topology.edges());
  Rng rng(5);
  uint64_t edges = 0;
  for (int k = 0; k < 20; ++k) {
    const Cone cone = coneTowards(rng, {0, 0, 0}, 1, 1.3f, 5);
    ConeBuffer a(64), b(64);
    a.reset(cone);
    b.reset(cone);
    SilhouetteMesh::Counts ca, cb;
    shared.draw(a, cone.origin, ca);
    own.draw(b, cone.origin, cb);
    a.fillEdges();
    b.fillEdges();
    EXPECT_EQ(ca.edges, cb.edges);
    EXPECT_EQ(a.coveredPixels(), b.coveredPixels());
    edges += ca.edges;
  }
  EXPECT_GT(edges, 0u);
}

// ConeBuffer::addEdge alone: the edges of a set of triangles, counted each of the four ways (towards either side,
// closed off via the top or the bottom guard plane), cover exactly what drawing the triangles covers: the back
// faces of a mesh seen from every side and distance, and soups of triangles scattered all round the guard frustum
// (beyond each of its planes) under cones with a finite and with no far plane (a light at infinity).
TEST(Silhouettes, EdgesCountedEachWayCoverWhatTheirTrianglesCover) {
  Rng rng(91);
  const Mesh m = makeBumpySphere({0, 0, 0}, 1, 3, 0.3f, 5);
  int mismatches = 0, covered[2] = {0, 0}, partial[2] = {0, 0};  // mesh, soups
  for (int k = 0; k < 48; ++k) {
    Cone cone = coneTowards(rng, {0, 0, 0}, 1, 1.5f, 4);  // beyond the bumps: no cut triangles
    std::vector<std::array<Vec3, 3>> tris;
    if (k % 2 == 0) {
      for (const auto& t : m.triangles)
        if (!facesPoint(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], cone.origin))
          tris.push_back({m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]});
    } else {
      if (k % 4 == 1) cone.tMax = INFINITY;
      // Triangles about the axis at depth 1 to 2, spread over three times the cone's width each way.
      const Vec3 u = normalize(cross(cone.axis, randomDirection(rng))), v = cross(cone.axis, u);
      for (int t = 0; t < 40; ++t) {
        const float z = 1 + rng.nextFloat();
        const Vec3 c = cone.origin + cone.axis * z + (u * (2 * rng.nextFloat() - 1) + v * (2 * rng.nextFloat() - 1)) *
                                                        (3 * cone.spread * z);
        std::array<Vec3, 3> tri;
        for (Vec3& p : tri) p = c + randomDirection(rng) * (cone.spread * z * (0.2f + 2 * rng.nextFloat()));
        tris.push_back(tri);
      }
    }
    ConeBuffer tri(64);
    tri.reset(cone);
    for (const auto& [a, b, c] : tris) tri.drawTriangle(a, b, c);
    covered[k % 2] += tri.coveredPixels();
    partial[k % 2] += !tri.isEmpty() && !tri.isFull();
    for (int way = 0; way < 4; ++way) {
      ConeBuffer sil(64);
      sil.reset(cone);
      addTriangleEdges(sil, tris, cone.origin, way);
      sil.fillEdges();
      mismatches += differingPixels(tri, sil);
    }
  }
  std::printf("edges each way: %d / %d partly covered buffers, %d / %d covered pixels (mesh / soups)\n", partial[0],
              partial[1], covered[0], covered[1]);
  EXPECT_EQ(mismatches, 0);
  for (int kind = 0; kind < 2; ++kind) {
    EXPECT_GT(partial[kind], 8) << kind;
    EXPECT_GT(covered[kind], 10000) << kind;
  }
}

TEST(Silhouettes, ClosedMeshesMatchTheTrianglePathBitForBit) {
  Rng rng(91);
  for (int level = 0; level <= 6; ++level) {
    const Mesh m = level < 2 ? makeIcosphere({0.3f, -0.2f, 0.1f}, 1.2f, level)
                             : makeBumpySphere({0.3f, -0.2f, 0.1f}, 1.2f, level, 0.25f, 7 + level);
    const SilhouetteMesh sm(m);
    Comparison c;
    const int cones = level >= 5 ? 12 : 40;
    for (int k = 0; k < cones; ++k) compare({&sm}, coneTowards(rng, {0.3f, -0.2f, 0.1f}, 1.2f, 1.3f, 5), k % 3 ? 64 : 100, c);
    std::printf("closed mesh %zu triangles: %d covered pixels, %.1f silhouette edges per cone, %d mismatches\n",
                m.triangles.size(), c.covered, double(c.edges) / cones, c.mismatches);
    EXPECT_EQ(c.mismatches, 0) << m.triangles.size() << " triangles";
    EXPECT_GT(c.partial, cones / 3) << m.triangles.size() << " triangles";
    EXPECT_GT(c.edges, 0u);
  }
}

// A mesh whose faces share no vertex index (a flat-shaded export, or one split at its seams) has the same edges by
// position: its silhouettes are those of the mesh with shared vertices, edge for edge, and the triangle path too
// culls the faces towards the apex (the mesh is closed).
TEST(Silhouettes, VerticesSplitPerFaceDrawTheEdgesOfTheSharedMesh) {
  Rng rng(41);
  const Mesh shared = makeBumpySphere({0.2f, 0, -0.1f}, 1.1f, 4, 0.25f, 9);
  const Mesh split = splitVerticesPerFace(shared);
  ASSERT_TRUE(MeshTopology(split).closed());
  const SilhouetteMesh a(shared), b(split);
  Comparison ca, cb;
  constexpr int kCones = 30;
  for (int k = 0; k < kCones; ++k) {
    const Cone cone = coneTowards(rng, {0.2f, 0, -0.1f}, 1.1f, 1.3f, 5);
    compare({&a}, cone, 64, ca);
    compare({&b}, cone, 64, cb);
  }
  std::printf("split per face: %.1f silhouette edges per cone (shared vertices: %.1f), %d mismatches\n",
              double(cb.edges) / kCones, double(ca.edges) / kCones, cb.mismatches);
  EXPECT_EQ(cb.mismatches, 0);
  EXPECT_EQ(cb.covered, ca.covered);
  EXPECT_EQ(cb.edges, ca.edges);
  EXPECT_EQ(cb.fallbacks, ca.fallbacks);
  EXPECT_GT(cb.partial, kCones / 3);
}

// A surface of two meshes (a file's parts, one per material): the parts' shapes cull by the closedness of the
// whole, as its silhouette mesh does, so the triangle path through the shapes and the silhouettes agree bit for
// bit, also where the cone's far plane ends inside the solid (where culling changes what the triangles cover).
TEST(Silhouettes, PartsOfOneSurfaceMatchTheirShapesTrianglePath) {
  const Mesh whole = makeBumpySphere({0, 0, 0}, 1, 4, 0.3f, 6);
  for (const bool oneSurface : {true, false}) {
    Scene scene;
    for (int half = 0; half < 2; ++half) {
      Mesh part = whole;
      std::erase_if(part.triangles, [&](const auto& t) {
        return (whole.positions[t[0]].y + whole.positions[t[1]].y + whole.positions[t[2]].y < 0) != (half == 0);
      });
      part.surface = oneSurface ? 4 : -1;
      scene.meshes.push_back(std::move(part));
    }
    const ShapeList shapes = makeShapes(scene);
    const MeshTopology* t0 = shapes[shapeIndexOfMesh(0)]->meshTopology();
    const MeshTopology* t1 = shapes[shapeIndexOfMesh(1)]->meshTopology();
    ASSERT_TRUE(t0 && t1);
    EXPECT_EQ(t0 == t1, oneSurface);
    EXPECT_EQ(t0->closed(), oneSurface);  // a half alone is open
    std::vector<ConePrimitive> prims;  // what the cone BVH holds: culled as the whole is closed
    for (size_t m = 0; m < 2; ++m) shapes[shapeIndexOfMesh(m)]->appendConePrimitives(uint32_t(m), prims);
    EXPECT_TRUE(
        std::all_of(prims.begin(), prims.end(), [&](const ConePrimitive& p) { return p.closedPart == oneSurface; }));
    std::vector<std::unique_ptr<SilhouetteMesh>> sil;
    for (const MeshTopology* t : oneSurface ? std::vector{t0} : std::vector{t0, t1})
      sil.push_back(std::make_unique<SilhouetteMesh>(*t));
    Rng rng(oneSurface ? 12 : 13);
    int mismatches = 0, partial = 0;
    for (int k = 0; k < 40; ++k) {
      const Cone cone = k % 2 ? coneTowards(rng, {0, 0, 0}, 1, 1.5f, 4, {-0.2f, 0.2f, 0.3f, 0.9f})  // far plane cut
                              : coneTowards(rng, {0, 0, 0}, 1, 1.3f, 5);
      ConeBuffer tri(64), edges(64);
      tri.reset(cone);
      edges.reset(cone);
      for (size_t m = 0; m < 2; ++m)
        for (uint32_t p = 0; p < scene.meshes[m].triangles.size(); ++p)
          shapes[shapeIndexOfMesh(m)]->drawShadow(p, cone, tri);
      SilhouetteMesh::Counts counts;
      for (const auto& sm : sil) sm->draw(edges, cone.origin, counts);
      edges.fillEdges();
      partial += !tri.isEmpty() && !tri.isFull();
      mismatches += differingPixels(tri, edges);
    }
    EXPECT_EQ(mismatches, 0) << (oneSurface ? "one surface" : "two surfaces");
    EXPECT_GT(partial, 10);
  }
}

// A closed ball and an open floor in one mesh are drawn as the two would be apart: the ball's faces towards the
// apex culled, the floor's not, in both paths; bit for bit, with the fallback triangles of the two apart.
TEST(Silhouettes, ClosedAndOpenPartsOfOneMeshMatchTheTrianglePath) {
  const Mesh ball = makeBumpySphere({0, 0, 0}, 1, 4, 0.25f, 2);
  Mesh floor = plate(24, -1.3f);
  for (Vec3& p : floor.positions) p = {1.5f * p.x, p.y, 1.5f * p.z};
  const Mesh both = joinMeshes({&ball, &floor});
  const SilhouetteMesh sBoth(both), sBall(ball), sFloor(floor);
  Rng rng(31);
  Comparison joinedCmp, apart;
  for (int k = 0; k < 40; ++k) {
    const Cone cone = k % 2 ? coneTowards(rng, {0, 0, 0}, 1, 1.5f, 4, {-0.2f, 0.2f, 0.3f, 0.9f})  // far plane cut
                            : coneTowards(rng, {0, 0, 0}, 1, 1.3f, 5);
    compare({&sBoth}, cone, 64, joinedCmp);
    compare({&sBall, &sFloor}, cone, 64, apart);
  }
  EXPECT_EQ(joinedCmp.mismatches, 0);
  EXPECT_EQ(joinedCmp.covered, apart.covered);
  EXPECT_EQ(joinedCmp.fallbacks, apart.fallbacks);
  EXPECT_GT(apart.fallbacks, 0u);
  EXPECT_GT(joinedCmp.partial, 10);
}

// Rough surfaces fold many times as seen from a grazing apex: each fold is a loop of silhouette edges that raises
// the winding inside the outline, and the non-zero rule must still give exactly the triangles' coverage.
TEST(Silhouettes, RoughMeshesFoldsMatchTheTrianglePathBitForBit) {
  Rng rng(23);
  for (const float roughness : {0.0f, 0.5f, 1.0f}) {
    const Mesh m = roughen(makeBumpySphere({0.1f, 0.2f, -0.3f}, 1.0f, 5, 0.2f, 4), roughness, 8);
    ASSERT_TRUE(MeshTopology(m).closed());
    const SilhouetteMesh sm(m);
    Comparison c;
    constexpr int kCones = 24;
    for (int k = 0; k < kCones; ++k) compare({&sm}, coneTowards(rng, {0.1f, 0.2f, -0.3f}, 1.0f, 1.3f, 4), 64, c);
    std::printf("roughness %.1f: %.1f silhouette edges per cone, %d partial cones, %d mismatches\n", roughness,
                double(c.edges) / kCones, c.partial, c.mismatches);
    EXPECT_EQ(c.mismatches, 0) << "roughness " << roughness;
    EXPECT_GT(c.partial, kCones / 4) << "roughness " << roughness;
    if (roughness > 0) {
      EXPECT_GT(c.edges, 3u * kCones * 20) << "folds drawn";
    }
  }
}

TEST(Silhouettes, OverlappingOpenAndNonManifoldMeshesMatchTheTrianglePath) {
  Rng rng(92);
  const Mesh a = makeBumpySphere({0, 0, 0}, 1, 4, 0.3f, 1), b = makeBumpySphere({0.8f, 0.3f, 0}, 0.7f, 3, 0.3f, 2);
  Mesh hemi = makeBumpySphere({0.2f, -0.5f, 0.4f}, 0.9f, 4, 0.1f, 3);  // open: the lower half removed
  std::erase_if(hemi.triangles, [&](const auto& t) { return hemi.positions[t[0]].y + hemi.positions[t[1]].y + hemi.positions[t[2]].y < -1.5f; });
  Mesh fins = b;  // non-manifold: a fin on every 7th triangle's first edge
  for (size_t t = 0; t < b.triangles.size(); t += 7) {
    fins.positions.push_back(b.positions[b.triangles[t][2]] * 1.3f);
    fins.triangles.push_back({b.triangles[t][1], b.triangles[t][0], uint32_t(fins.positions.size() - 1)});
  }
  ASSERT_FALSE(MeshTopology(hemi).closed());
  ASSERT_FALSE(MeshTopology(fins).closed());
  const SilhouetteMesh sa(a), sb(b), sh(hemi), sf(fins);
  Comparison overlap, open, nonManifold;
  for (int k = 0; k < 40; ++k) {
    compare({&sa, &sb}, coneTowards(rng, {0, 0, 0}, 1.2f, 1.4f, 5), 64, overlap);
    compare({&sh}, coneTowards(rng, {0, 0, 0}, 1.2f, 1.4f, 5), 64, open);
    compare({&sf, &sa}, coneTowards(rng, {0, 0, 0}, 1.2f, 1.5f, 5), 64, nonManifold);
  }
  for (const auto& [name, c] : {std::pair{"overlapping", overlap}, {"open", open}, {"non-manifold", nonManifold}}) {
    EXPECT_EQ(c.mismatches, 0) << name;
    EXPECT_GT(c.partial, 10) << name;
    EXPECT_GT(c.covered, 10000) << name;
  }
}

// Meshes cut by the near plane (the apex inside or on the mesh: a receiver shadowing itself) or by the far plane
// (the light inside the mesh's extent): the cut triangles are drawn as triangles, the rest by silhouettes.
TEST(Silhouettes, MeshesStraddlingNearOrFarPlaneAndReceiversOnTheMeshMatch) {
  Rng rng(93);
  const Mesh m = makeBumpySphere({0, 0, 0}, 1, 5, 0.3f, 4);
  const SilhouetteMesh sm(m);
  Comparison inside, farCut, receiver;
  for (int k = 0; k < 30; ++k) {
    compare({&sm}, coneTowards(rng, {0, 0, 0}, 1, 0.0f, 0.6f), 64, inside);
    compare({&sm}, coneTowards(rng, {0, 0, 0}, 1, 1.5f, 4, {-0.2f, 0.2f, 0.3f, 0.9f}), 64, farCut);
    // A receiver on the mesh: a triangle's centroid lifted by a small offset along its normal, as the renderer
    // spawns shadow cones (tMin a quarter of the offset), towards a light on the outer side.
    const auto& t = m.triangles[rng.nextU32() % m.triangles.size()];
    const Vec3 p = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0f;
    const Vec3 n = normalize(cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
    const Vec3 apex = p + n * 1e-4f;
    Vec3 dir = randomDirection(rng);
    if (dot(dir, n) < 0.2f) dir = normalize(dir + n * 1.5f);
    Cone cone = Cone::toSphere(apex, apex + dir * 4.0f, 0.3f + rng.nextFloat());
    cone.tMin = 0.25e-4f;
    compare({&sm}, cone, 64, receiver);
  }
  for (const auto& [name, c] : {std::pair{"apex inside", inside}, {"far plane cut", farCut}, {"receiver on mesh", receiver}}) {
    EXPECT_EQ(c.mismatches, 0) << name;
    EXPECT_GT(c.covered, 2000) << name;
  }
  // From well inside, the triangles the near plane cuts lie at right angles to the axis, wholly beyond a side plane:
  // they cover nothing and are not drawn. Near the surface and at the far plane, cut triangles are drawn.
  EXPECT_EQ(inside.fallbacks, 0u);
  EXPECT_GT(farCut.fallbacks, 0u);
  EXPECT_GT(receiver.fallbacks, 0u);
}

/// Draws `cone` by the search and by the scan of all edges and expects the same edges and fallback triangles drawn
/// (what is drawn is decided per edge, whatever finds it; the search's tests only skip what cannot count). Returns
/// the number of edges drawn.
int expectSearchDrawsWhatTheScanDraws(const SilhouetteMesh& sm, const Cone& cone, const std::string& what) {
  std::set<uint32_t> edges[2], tris[2];
  SilhouetteMesh::Counts counts[2];
  for (int brute = 0; brute < 2; ++brute) {
    ConeBuffer buf(64);
    buf.reset(cone);
    sm.draw(
        buf, cone.origin, counts[brute], brute == 1, [&](uint32_t e) { edges[brute].insert(e); },
        [&](uint32_t t) { tris[brute].insert(t); });
  }
  EXPECT_EQ(edges[0], edges[1]) << "edges, " << what;
  EXPECT_EQ(tris[0], tris[1]) << "triangles, " << what;
  EXPECT_EQ(counts[0].edges, counts[1].edges) << what;
  EXPECT_EQ(counts[0].fallbacks, counts[1].fallbacks) << what;
  return int(edges[1].size());
}

// The hierarchy draws exactly the edges (and fallback triangles) the scan of all edges draws, over random meshes and
// apexes.
TEST(Silhouettes, SearchDrawsExactlyWhatTheBruteForceScanDraws) {
  Rng rng(94);
  int found = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Mesh m = makeBumpySphere({0, 0, 0}, 1, 2 + trial % 4, 0.4f * rng.nextFloat(), 100 + trial);
    // Every third mesh open (its cap cut off): its boundary edges and the nodes above them are never skipped.
    if (trial % 3 == 2) std::erase_if(m.triangles, [&](const auto& t) { return m.positions[t[0]].y > 0.6f; });
    const SilhouetteMesh sm(m);
    for (int k = 0; k < 12; ++k) {
      Cone cone = coneTowards(rng, {0, 0, 0}, 1, k % 3 == 0 ? 0.0f : 1.1f, 4,
                              k % 2 ? LightPlacement{-0.2f, 0.2f, 0.3f, 0.9f} : LightPlacement{});
      if (k >= 10) cone.tMax = INFINITY;  // a light at infinity: no far plane among the region's
      found += expectSearchDrawsWhatTheScanDraws(sm, cone, "trial " + std::to_string(trial) + " cone " + std::to_string(k));
    }
  }
  // A flat open plate of 30,000 edges: nodes of one facing above its boundary edges, which must not be skipped.
  const Mesh flat = plate(100, 0);
  const SilhouetteMesh plateMesh(flat);
  for (int k = 0; k < 20; ++k)
    found += expectSearchDrawsWhatTheScanDraws(plateMesh, coneTowards(rng, {0, 0, 0}, 1, 1.1f, 3), "plate cone " + std::to_string(k));
  EXPECT_GT(found, 2000);
}

// The hierarchy's bounds hold for every edge and face below each node, those found from the faces and those merged
// from the children (nodes of more than 2048 edges): boxes, the skippable flags and the facing bounds, on a bumpy
// sphere, flat patches, a long thin mesh, an open one (a sphere with a hole), nested flat-faced spheres and stacked
// plates (one node then holds separate parallel sheets).
TEST(Silhouettes, BoundsHoldForEveryFaceBelow) {
  Mesh thin = makeBumpySphere({0, 0, 0}, 1, 5, 0.2f, 8);
  for (Vec3& p : thin.positions) p = {p.x * 40, p.y, p.z * 0.05f};
  Mesh holed = makeBumpySphere({0, 0, 0}, 1, 5, 0.2f, 9);
  std::erase_if(holed.triangles, [&](const auto& t) { return holed.positions[t[0]].y > 0.8f; });
  // Icosahedra split at edge midpoints: closed, with faces of thousands of coplanar triangles, whose nodes' merged
  // bounds are tight; nested, a node holds parallel sheets of both.
  const Mesh outer = subdivideMidpoints(makeIcosphere({0, 0, 0}, 1.05f, 0), 6);
  const Mesh inner = subdivideMidpoints(makeIcosphere({0, 0, 0}, 1, 0), 6);
  const Mesh nested = joinMeshes({&outer, &inner});
  // Eight plates stacked far apart: the top levels split them apart, so the nodes over pairs of plates, lanes of
  // the root's record, merge children whose planes lie apart along their normals.
  Mesh plates = plate(40, 0);
  for (int k = 1; k < 8; ++k) {
    const Mesh next = plate(40, 3.0f * k);
    plates = joinMeshes({&plates, &next});
  }
  // A closed ball and an open floor in one mesh: lanes over the ball are closed, those over the floor or both not.
  const Mesh ball = makeBumpySphere({0, 2, 0}, 1, 5, 0.2f, 5);
  const Mesh floor = plate(60, 0);
  const Mesh ballAndFloor = joinMeshes({&ball, &floor});
  const std::vector<std::pair<const char*, Mesh>> meshes = {
      {"bumpy sphere", makeBumpySphere({0, 0, 0}, 1, 6, 0.3f, 6)},
      {"flat patches", subdivideMidpoints(makeBumpySphere({0, 0, 0}, 1, 3, 0.3f, 7), 2)},
      {"thin", thin}, {"holed", holed}, {"nested", nested}, {"plates", plates}, {"ball and floor", ballAndFloor}};
  size_t merged = 0;
  for (const auto& [name, m] : meshes) {
    const SilhouetteMesh::BoundCheck c = SilhouetteMesh(m).checkBounds();
    EXPECT_EQ(c.failures, 0u) << name;
    EXPECT_GT(c.facingBounds, m.triangles.size() / 64) << name;
    const std::string n = name;
    if (n == "holed" || n == "plates") {
      EXPECT_EQ(c.closedLanes, 0u) << name;
    } else if (n == "ball and floor") {
      EXPECT_GT(c.closedLanes, c.lanes / 4) << name;
      EXPECT_LT(c.closedLanes, c.lanes) << name;
    } else {
      EXPECT_EQ(c.closedLanes, c.lanes) << name;
    }
    merged += c.merged;
  }
  std::printf("bounds: %zu merged facing bounds below a chord of 1 checked\n", merged);
  EXPECT_GT(merged, 20u);
}

// Flat patches (a coarse bumpy sphere split at edge midpoints: many coplanar faces per node) are where the search's
// plane-offset bound is tightest; apexes lying in a face's plane or on a vertex are its limit cases. The search
// still draws exactly what the scan draws, and the buffer equals the triangle path's.
TEST(Silhouettes, SearchOnFlatPatchesWithApexesInTheirPlanes) {
  Rng rng(95);
  const Mesh m = subdivideMidpoints(makeBumpySphere({0, 0, 0}, 1, 2, 0.3f, 5), 3);
  const SilhouetteMesh sm(m);
  int found = 0;
  Comparison c;
  for (int k = 0; k < 60; ++k) {
    const auto& t = m.triangles[rng.nextU32() % m.triangles.size()];
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &p = m.positions[t[2]];
    // In the face's plane (outside the mesh, mostly), or exactly on a vertex for every fourth cone.
    const float u = 4 * rng.nextFloat() - 2, v = 4 * rng.nextFloat() - 2;
    const Vec3 apex = k % 4 == 0 ? a : a + (b - a) * u + (p - a) * v;
    // Towards the outline as seen from the apex (as coneTowards aims), so that the mesh covers the light in part.
    const float d = length(apex);
    const Vec3 toC = apex * (-1 / d), perp = normalize(cross(toC, randomDirection(rng)));
    const float angle = (d > 1 ? std::asin(1 / d) : 0.5f * kPi) * (0.8f + 0.4f * rng.nextFloat());
    const Vec3 dir = toC * std::cos(angle) + perp * std::sin(angle);
    Cone cone = Cone::toSphere(apex, apex + dir * 4.0f, 0.5f + rng.nextFloat());
    cone.tMin = 1e-4f;
    found += expectSearchDrawsWhatTheScanDraws(sm, cone, "cone " + std::to_string(k));
    compare({&sm}, cone, 64, c);
  }
  std::printf("flat patches, %zu triangles: %d edges kept by the scan, %d partly covered cones of 60, %d mismatches\n",
              m.triangles.size(), found, c.partial, c.mismatches);
  EXPECT_GT(found, 200);
  EXPECT_EQ(c.mismatches, 0);
  EXPECT_GT(c.partial, 10);
}

#if defined(__SSE__)
// Under flush-to-zero or denormals-are-zero (which a host process may set), the leaves' float facing filter loses
// its error bound: the search detects it and decides every face by the double test, and still matches the
// triangle path bit for bit.
/// Sets MXCSR's flush-to-zero / denormals-are-zero bits for its lifetime (restored even when a test throws).
class FloatModeGuard {
 public:
  static constexpr unsigned kFlushToZero = 0x8000, kDenormalsAreZero = 0x0040;  // MXCSR bits 15 and 6
  explicit FloatModeGuard(unsigned bits) : m_saved(_mm_getcsr()) { _mm_setcsr(m_saved | bits); }
  ~FloatModeGuard() { _mm_setcsr(m_saved); }
  FloatModeGuard(const FloatModeGuard&) = delete;
  FloatModeGuard& operator=(const FloatModeGuard&) = delete;

 private:
  unsigned m_saved;
};

TEST(Silhouettes, FlushToZeroIsDetectedAndTheExactFacingTestStillMatches) {
  if (!gradualUnderflow()) GTEST_SKIP() << "this process already runs with flush-to-zero or denormals-are-zero";
  constexpr unsigned kBoth = FloatModeGuard::kFlushToZero | FloatModeGuard::kDenormalsAreZero;
  for (const unsigned mode : {FloatModeGuard::kFlushToZero, FloatModeGuard::kDenormalsAreZero, kBoth}) {
    bool detected;
    {
      const FloatModeGuard guard(mode);
      detected = !gradualUnderflow();
    }
    EXPECT_TRUE(detected) << "MXCSR bits " << mode;
  }
  Rng rng(96);
  const Mesh m = subdivideMidpoints(makeBumpySphere({0, 0, 0}, 1, 2, 0.3f, 5), 2);
  const SilhouetteMesh sm(m);
  Comparison c;
  {
    const FloatModeGuard guard(kBoth);
    for (int k = 0; k < 40; ++k) compare({&sm}, coneTowards(rng, {0, 0, 0}, 1.3f, 1.05f, 3), 64, c);
  }
  std::printf("flush-to-zero: %d partly covered cones of 40, %d mismatches\n", c.partial, c.mismatches);
  EXPECT_EQ(c.mismatches, 0);
  EXPECT_GT(c.partial, 5);
}
#endif

// Far from the origin, where the search's float node records round their box centres by up to half an ulp of the
// coordinates (0.016 here, for a mesh of radius 10): flat patches seen from their own vertices and from points near
// their planes, and cones towards the outline, 3e5 units from the origin. The search still draws exactly what the
// scan draws, and the buffer equals the triangle path's.
TEST(Silhouettes, SearchFarFromTheOriginDrawsWhatTheScanDraws) {
  Rng rng(96);
  const Vec3 centre{3e5f, -2e5f, 1.5e5f};
  const float r = 10;
  Mesh m = subdivideMidpoints(makeBumpySphere({0, 0, 0}, r, 2, 0.3f, 7), 2);
  for (Vec3& p : m.positions) p = p + centre;
  const SilhouetteMesh sm(m);
  int found = 0;
  Comparison c;
  for (int k = 0; k < 120; ++k) {
    Cone cone;
    if (k % 3 == 2) {
      cone = coneTowards(rng, centre, r, k % 2 ? 0.0f : 1.1f, 4);
    } else {
      const auto& t = m.triangles[rng.nextU32() % m.triangles.size()];
      const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &p = m.positions[t[2]];
      const Vec3 apex = k % 3 == 0 ? a : a + (b - a) * (4 * rng.nextFloat() - 2) + (p - a) * (4 * rng.nextFloat() - 2);
      const Vec3 toC = normalize(centre - apex), perp = normalize(cross(toC, randomDirection(rng)));
      const float d = length(apex - centre) / r;
      const float angle = (d > 1 ? std::asin(1 / d) : 0.5f * kPi) * (0.8f + 0.4f * rng.nextFloat());
      cone = Cone::toSphere(apex, apex + (toC * std::cos(angle) + perp * std::sin(angle)) * (4 * r), (0.5f + rng.nextFloat()) * r);
      cone.tMin = 1e-3f;
    }
    found += expectSearchDrawsWhatTheScanDraws(sm, cone, "cone " + std::to_string(k));
    compare({&sm}, cone, 64, c);
  }
  std::printf("3e5 from the origin: %d edges kept by the scan, %d partly covered cones of 120, %d mismatches\n",
              found, c.partial, c.mismatches);
  EXPECT_GT(found, 300);
  EXPECT_GT(c.partial, 20);
  EXPECT_EQ(c.mismatches, 0);
}

// Visible fractions behind tessellated spheres against the exact two-cap overlap, as for the triangle path.
TEST(Silhouettes, TessellatedSpheresMatchExactCapOverlap) {
  const Vec3 light{0, 4, 0}, occ{0, 1.6f, 0};
  const float R = 1, r = 0.65f;
  for (int level = 3; level <= 6; ++level) {
    const Mesh m = makeIcosphere(occ, r, level);
    const SilhouetteMesh sm(m);
    ConeBuffer buf(64);
    double mean = 0, worst = 0;
    int count = 0;
    for (int a = 0; a < 7; ++a)
      for (int b = 0; b < 7; ++b) {
        const Vec3 x{-2.0f + 4.0f * a / 6, 0, -2.0f + 4.0f * b / 6};
        buf.reset(Cone::toSphere(x, light, R));
        SilhouetteMesh::Counts counts;
        sm.draw(buf, x, counts);
        buf.fillEdges();
        const double err = std::fabs(buf.visibleFraction() - exactVisible(x, light, R, {{occ, r}}));
        mean += err;
        worst = std::max(worst, err);
        ++count;
      }
    mean /= count;
    std::printf("silhouettes, icosphere %zu triangles N=64: |visible - exact| mean %.5f max %.5f\n", m.triangles.size(),
                mean, worst);
    EXPECT_LT(mean, 0.0015) << m.triangles.size();
    EXPECT_LT(worst, 0.006) << m.triangles.size();
  }
}
