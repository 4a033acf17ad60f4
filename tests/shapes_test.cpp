// The shape classes (src/shapes/): each shape's ray hit against its surface, its cone-buffer coverage and its
// colour-buffer items against rays through the pixel centres, and the tagged-primitive dispatch for shapes without
// a fast path of their own.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/cone_bvh.h"
#include "accel/ray_accel.h"
#include "cone/cone_buffer.h"
#include "cone/surface_buffer.h"
#include "core/rng.h"
#include "scene/mesh_topology.h"
#include "shapes/primitive_draw.h"
#include "test_scenes.h"

namespace ct {
namespace {

using test::addMaterial;
using test::addPlane;
using test::addQuad;
using test::addSphere;

enum class Which { Mesh, Sphere, Plane };

/// A scene of one shape: a tilted quad, a sphere or a tilted plane, all in front of the origin along -z.
Scene oneShape(Which which) {
  Scene s;
  const uint32_t m = addMaterial(s, "m", Color(0.5f));
  addMaterial(s, "other", Color(0.2f));
  switch (which) {
    case Which::Mesh: addQuad(s, {-1.2f, -0.9f, -4}, {2.1f, 0.3f, -0.8f}, {0.2f, 1.7f, 0.5f}, m); break;
    case Which::Sphere: addSphere(s, {0.2f, -0.1f, -4}, 0.8f, m); break;
    case Which::Plane: addPlane(s, {0, -1, 0}, {0.1f, 1, 0.2f}, m); break;
  }
  return s;
}

Cone viewCone() {
  Cone c;
  c.origin = {0, 0, 0};
  c.axis = normalize(Vec3{0.05f, -0.1f, -1});
  c.spread = 0.45f;
  c.tMin = 0.01f;
  c.tMax = INFINITY;
  return c;
}

/// Draws every primitive of the scene's one shape into a shadow buffer: its cone primitives through the dispatch,
/// or the shape itself when unbounded.
void drawShadowOf(const ShapeList& shapes, const Cone& cone, ConeBuffer& buffer) {
  for (uint32_t k = 0; k < shapes.size(); ++k) {
    if (shapes[k]->unbounded()) {
      shapes[k]->drawShadow(0, cone, buffer);
      continue;
    }
    std::vector<ConePrimitive> prims;
    shapes[k]->appendConePrimitives(k, prims);
    for (const ConePrimitive& p : prims) drawPrimitiveShadow(p, shapes, cone, buffer);
  }
}

void drawSurfaceOf(const ShapeList& shapes, const Cone& cone, SurfaceBuffer& buffer) {
  for (uint32_t k = 0; k < shapes.size(); ++k) {
    if (shapes[k]->unbounded()) {
      shapes[k]->drawSurface(0, cone, buffer, {k, 0}, 0);
      continue;
    }
    std::vector<ConePrimitive> prims;
    shapes[k]->appendConePrimitives(k, prims);
    for (const ConePrimitive& p : prims) drawPrimitiveSurface(p, shapes, cone, buffer, 0);
  }
}

class EachShape : public ::testing::TestWithParam<Which> {};

// Rays that meet the shape: the hit lies on its surface (pointHit moves it by no more than rounding), with the
// shape's material, and pointHit at the hit gives back the same surface.
TEST_P(EachShape, RayHitLiesOnTheSurfaceAndAgreesWithPointHit) {
  const Scene scene = oneShape(GetParam());
  const RayAccel accel(scene);
  ASSERT_EQ(accel.shapes().size(), 1u);
  const Shape& shape = accel.shape(0);
  Rng rng(5);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 d = normalize(Vec3{rng.nextFloat() - 0.5f, rng.nextFloat() - 0.6f, -1});
    SurfaceHit h;
    if (!accel.intersect(Ray{{0, 0, 0}, d}, h)) continue;
    ++hits;
    ASSERT_FALSE(h.light);
    ASSERT_EQ(h.shape, &shape);
    EXPECT_EQ(h.material, 0u);
    EXPECT_NEAR(length(h.p - d * h.t), 0.0f, 1e-5f * h.t);
    SurfaceHit q;
    shape.pointHit(h.p, h.prim, q);
    EXPECT_NEAR(length(q.p - h.p), 0.0f, 1e-5f * h.t);
    EXPECT_NEAR(dot(q.ng, h.ng), 1.0f, 1e-5f);
    EXPECT_NEAR(dot(q.ns, h.ns), 1.0f, 1e-5f);
    EXPECT_EQ(q.prim, h.prim);
    EXPECT_EQ(q.material, h.material);
    EXPECT_NEAR(length(h.ng), 1.0f, 1e-5f);
  }
  EXPECT_GT(hits, 200);
}

// The shadow buffer's coverage of the shape is what rays through the pixel centres see, and the colour buffer's
// item and depth per pixel are the ray's shape, primitive and distance.
TEST_P(EachShape, ConeBufferCoverageAndItemsMatchRays) {
  const Scene scene = oneShape(GetParam());
  const RayAccel accel(scene);
  const Cone cone = viewCone();
  constexpr int kN = 64;
  ConeBuffer shadow(kN);
  shadow.reset(cone);
  drawShadowOf(accel.shapes(), cone, shadow);
  SurfaceBuffer colour(kN);
  colour.reset(cone);
  drawSurfaceOf(accel.shapes(), cone, colour);

  int disc = 0, covered = 0, coverMismatch = 0, itemMismatch = 0, depthChecked = 0;
  for (int j = 0; j < kN; ++j)
    for (int i = shadow.discBegin(j); i < shadow.discEnd(j); ++i) {
      ++disc;
      const Vec3 d = shadow.view().pixelDirectionWorld(i, j);
      SurfaceHit h;
      const bool seen = accel.intersect(Ray{cone.origin, d}, h);
      covered += seen;
      coverMismatch += seen != shadow.isCovered(i, j);
      const uint32_t id = colour.itemAt(i, j);
      if (seen != (id != SurfaceBuffer::kBackground)) {
        ++itemMismatch;
        continue;
      }
      if (!seen) continue;
      const SurfaceItem& it = colour.item(id);
      if (it.object != h.geom || it.prim != h.prim) {
        ++itemMismatch;
        continue;
      }
      EXPECT_NEAR(length(colour.pointAt(i, j) - cone.origin), h.t, 1e-4 * h.t) << i << "," << j;
      ++depthChecked;
    }
  EXPECT_GT(covered, disc / 20);
  // Both sample the pixel centres (measured: no pixel differs); a few outline pixels may round either way.
  EXPECT_LE(coverMismatch, 4) << "of " << disc;
  EXPECT_LE(itemMismatch, 4) << "of " << disc;
  EXPECT_GE(depthChecked, covered - 4);
}

// Each shape's virtual drawing (what the cone tracers use for shapes without a fast path, and for unbounded ones)
// covers exactly what the inline fast paths cover.
TEST_P(EachShape, VirtualDrawingEqualsTheFastPath) {
  const Scene scene = oneShape(GetParam());
  const ShapeList shapes = makeShapes(scene);
  const Cone cone = viewCone();
  ConeBuffer fast(48), slow(48);
  fast.reset(cone);
  slow.reset(cone);
  drawShadowOf(shapes, cone, fast);
  std::vector<ConePrimitive> prims;
  shapes[0]->appendConePrimitives(0, prims);
  if (prims.empty()) prims.push_back({});  // an unbounded shape: primitive 0
  for (const ConePrimitive& p : prims) shapes[0]->drawShadow(p.prim, cone, slow);
  EXPECT_GT(fast.coveredPixels(), 0);
  EXPECT_EQ(fast.coveredPixels(), slow.coveredPixels());
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 48; ++i) ASSERT_EQ(fast.isCovered(i, j), slow.isCovered(i, j)) << i << "," << j;
}

INSTANTIATE_TEST_SUITE_P(Shapes, EachShape, ::testing::Values(Which::Mesh, Which::Sphere, Which::Plane),
                         [](const auto& info) {
                           return info.param == Which::Mesh ? "Mesh" : info.param == Which::Sphere ? "Sphere" : "Plane";
                         });

TEST(Shapes, TableOrderBoundsAndSelfVisibility) {
  Scene s;
  const uint32_t m = addMaterial(s, "m", Color(1));
  addPlane(s, {0, -1, 0}, {0, 1, 0}, m);
  addSphere(s, {0, 0, -3}, 1, m);
  addQuad(s, {-1, -1, -5}, {2, 0, 0}, {0, 2, 0}, m);
  const ShapeList shapes = makeShapes(s);
  ASSERT_EQ(shapes.size(), 3u);
  // Meshes, spheres, planes.
  EXPECT_EQ(shapes[0]->describe(1), "objects[0] quad triangle 1");
  EXPECT_EQ(shapes[1]->describe(0), "objects[0] sphere");
  EXPECT_EQ(shapes[2]->describe(0), "objects[0] plane");
  EXPECT_EQ(shapeIndexOfMesh(0), 0u);
  // Only the mesh has a topology, over its own mesh.
  ASSERT_NE(shapes[0]->meshTopology(), nullptr);
  EXPECT_EQ(&shapes[0]->meshTopology()->mesh(), &s.meshes[0]);
  EXPECT_EQ(shapes[1]->meshTopology(), nullptr);
  EXPECT_EQ(shapes[2]->meshTopology(), nullptr);
  EXPECT_FALSE(shapes[0]->unbounded());
  EXPECT_FALSE(shapes[1]->unbounded());
  EXPECT_TRUE(shapes[2]->unbounded());
  const Bounds3 b = shapes[1]->bounds();
  EXPECT_EQ(b.lo, (Vec3{-1, -1, -4}));
  EXPECT_EQ(b.hi, (Vec3{1, 1, -2}));
  const Bounds3 q = shapes[0]->bounds();
  EXPECT_EQ(q.lo, (Vec3{-1, -1, -5}));
  EXPECT_EQ(q.hi, (Vec3{1, 1, -5}));
  // Reflectors in their own secondary cones: a mesh always, a sphere from inside only, a plane never.
  EXPECT_TRUE(shapes[0]->seesItself({0, 0, 0}));
  EXPECT_TRUE(shapes[1]->seesItself({0, 0.5f, -3}));
  EXPECT_FALSE(shapes[1]->seesItself({0, 0, 0}));
  EXPECT_FALSE(shapes[2]->seesItself({0, 0, 0}));
}

// The quad's chart gives the texture coordinates of its corners and interpolates linearly between them.
TEST(Shapes, MeshUvChartInterpolatesTheVertexCoordinates) {
  Scene s;
  const uint32_t m = addMaterial(s, "m", Color(1));
  addQuad(s, {-1, -1, -5}, {2, 0, 0}, {0, 2, 1}, m);  // uvs (0,1) (1,1) (1,0) (0,0)
  addSphere(s, {0, 0, -3}, 1, m);
  const ShapeList shapes = makeShapes(s);
  const Mesh& mesh = s.meshes[0];
  for (uint32_t t = 0; t < 2; ++t) {
    const std::optional<UvChart> c = shapes[0]->uvChart(t);
    ASSERT_TRUE(c);
    for (uint32_t v : mesh.triangles[t]) {
      const Vec2 st = c->at(mesh.positions[v]);
      EXPECT_NEAR(st.x, mesh.uvs[v].x, 1e-6f);
      EXPECT_NEAR(st.y, mesh.uvs[v].y, 1e-6f);
    }
    const Vec2 mid = c->at(mesh.positions[0] * 0.5f + mesh.positions[2] * 0.5f);
    EXPECT_NEAR(mid.x, 0.5f, 1e-6f);
    EXPECT_NEAR(mid.y, 0.5f, 1e-6f);
  }
  EXPECT_FALSE(shapes[1]->uvChart(0));
}

/// A shape without a fast path: a sphere that hands the cone BVH ConePrimitive::Kind::Shape records, as a new
/// shape class would, so that the cone tracers reach it through its virtual drawing.
class BoxedSphere final : public Shape {
 public:
  explicit BoxedSphere(const Sphere& s) : m_inner(makeSphereShape(s)) {}
  Bounds3 bounds() const override { return m_inner->bounds(); }
  unsigned attachEmbree(RTCDeviceTy* d, RTCSceneTy* s) const override { return m_inner->attachEmbree(d, s); }
  void pointHit(const Vec3& p, uint32_t prim, SurfaceHit& hit) const override { m_inner->pointHit(p, prim, hit); }
  uint32_t material() const override { return m_inner->material(); }
  void appendConePrimitives(uint32_t object, std::vector<ConePrimitive>& out) const override {
    ConePrimitive p;
    p.kind = ConePrimitive::Kind::Shape;
    p.object = object;
    p.v0 = bounds().lo;
    p.v1 = bounds().hi;
    out.push_back(p);
  }
  std::optional<bool> drawShadow(uint32_t prim, const Cone& cone, ConeBuffer& buffer) const override {
    ++shadowCalls;
    return m_inner->drawShadow(prim, cone, buffer);
  }
  bool drawSurface(uint32_t prim, const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item,
                   int side) const override {
    ++surfaceCalls;
    return m_inner->drawSurface(prim, cone, buffer, item, side);
  }
  std::string describe(uint32_t prim) const override { return m_inner->describe(prim); }
  bool seesItself(const Vec3& viewer) const override { return m_inner->seesItself(viewer); }
  mutable int shadowCalls = 0, surfaceCalls = 0;

 private:
  std::unique_ptr<Shape> m_inner;
};

TEST(Shapes, GenericPrimitivesReachTheShapeThroughTheBvh) {
  Scene s;
  const uint32_t m = addMaterial(s, "m", Color(1));
  addSphere(s, {0.3f, 0.1f, -4}, 0.7f, m);
  addSphere(s, {-0.6f, -0.3f, -6}, 0.9f, m);
  const ShapeList fast = makeShapes(s);
  ShapeList boxed;
  for (const Sphere& sp : s.spheres) boxed.push_back(std::make_unique<BoxedSphere>(sp));
  const ConeBvh fastBvh(fast, ConeBvhOptions{}), boxedBvh(boxed, ConeBvhOptions{});
  ASSERT_EQ(boxedBvh.primitiveCount(), 2u);
  EXPECT_EQ(boxedBvh.bounds().lo.x, fastBvh.bounds().lo.x);
  const Cone cone = viewCone();
  ConeBuffer a(48), b(48);
  a.reset(cone);
  b.reset(cone);
  fastBvh.query(cone, [&](const ConePrimitive& p) { drawPrimitiveShadow(p, fast, cone, a); });
  boxedBvh.query(cone, [&](const ConePrimitive& p) { drawPrimitiveShadow(p, boxed, cone, b); });
  EXPECT_GT(a.coveredPixels(), 100);
  EXPECT_EQ(a.coveredPixels(), b.coveredPixels());
  SurfaceBuffer c(32), d(32);
  c.reset(cone);
  d.reset(cone);
  fastBvh.query(cone, [&](const ConePrimitive& p) { drawPrimitiveSurface(p, fast, cone, c, 0); });
  boxedBvh.query(cone, [&](const ConePrimitive& p) { drawPrimitiveSurface(p, boxed, cone, d, 0); });
  EXPECT_GT(c.coveredPixels(), 50);
  EXPECT_EQ(c.coveredPixels(), d.coveredPixels());
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      const bool shown = c.itemAt(i, j) != SurfaceBuffer::kBackground;
      ASSERT_EQ(shown, d.itemAt(i, j) != SurfaceBuffer::kBackground);
      if (shown) {
        EXPECT_EQ(c.item(c.itemAt(i, j)).object, d.item(d.itemAt(i, j)).object);
      }
    }
  int shadowCalls = 0, surfaceCalls = 0;
  for (const auto& sh : boxed) {
    shadowCalls += static_cast<const BoxedSphere&>(*sh).shadowCalls;
    surfaceCalls += static_cast<const BoxedSphere&>(*sh).surfaceCalls;
  }
  EXPECT_EQ(shadowCalls, 2);
  EXPECT_EQ(surfaceCalls, 2);
}

}  // namespace
}  // namespace ct
