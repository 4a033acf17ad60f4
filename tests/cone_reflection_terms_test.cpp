// The reflection cone tracer's terms one at a time against distributed rays with MIS (issue 10): the highlight
// of the light in a glossy sphere seen in a glossy floor, a diffuse sphere seen in a glossy floor, a glossy
// sphere seen in a glossy sphere; and the convergence of the first as the reflection buffer and its shading
// grid grow. Errors are the bias figures of image_compare's structuredError (noise averages out of them).
#include <gtest/gtest.h>

#include "io/image_compare.h"
#include "render/renderer.h"
#include "test_scenes.h"

using namespace ct;
using namespace ct::test;

namespace {

enum class Term { LightInGlossySphere, DiffuseSphere, GlossyInGlossy };

/// 64 x 36, spp 1, max_depth 2, ray shadows (so that only the reflections differ), a grey sky and ambient light
/// (relative block errors of black regions would weigh noise of no visible size).
Scene termScene(Term term) {
  Scene s;
  s.background = Color(0.2f);
  s.ambient = Color(0.05f);
  s.camera = Camera{{0, 1.0f, 5}, {0, 0.3f, 0}, {0, 1, 0}, 40};
  s.render.width = 64;
  s.render.height = 36;
  s.render.spp = 1;
  s.render.maxDepth = 2;
  s.render.shadows = ShadowMode::Rays;
  s.render.shadowSamples = 16;
  const uint32_t floor = addMaterial(s, "floor", Color(0), Color(0.8f), 60);
  const uint32_t glossy = addMaterial(s, "ball", Color(0), Color(0.8f), 80);
  const uint32_t diffuse = addMaterial(s, "matte", Color(0.7f, 0.5f, 0.3f));
  addSphereLight(s, {-1.5f, 3, -1}, 0.4f, Color(40));
  switch (term) {
    case Term::LightInGlossySphere:
      addPlane(s, {0, 0, 0}, {0, 1, 0}, floor);
      addSphere(s, {0.3f, 0.7f, 0}, 0.7f, glossy);
      break;
    case Term::DiffuseSphere:
      addPlane(s, {0, 0, 0}, {0, 1, 0}, floor);
      addSphere(s, {0.3f, 0.7f, 0}, 0.7f, diffuse);
      break;
    case Term::GlossyInGlossy:
      s.camera = Camera{{0, 1.2f, 5}, {0, 0.7f, 0}, {0, 1, 0}, 30};
      addPlane(s, {0, 0, 0}, {0, 1, 0}, diffuse);
      addSphere(s, {-0.5f, 0.7f, 0}, 0.7f, glossy);
      addSphere(s, {0.9f, 0.6f, -0.6f}, 0.6f, addMaterial(s, "ball2", Color(0), Color(0.8f), 30));
      break;
  }
  return s;
}

Image render(Scene s, ReflectionMode mode, int glossyBuffer = 32, int glossyGrid = 4) {
  s.render.reflections = mode;
  s.render.glossySamples = 512;
  s.render.glossyBuffer = glossyBuffer;
  s.render.glossyGrid = glossyGrid;
  return renderScene(s, RenderOptions{}).image;
}

double meanLuminance(const Image& img) {
  double sum = 0;
  for (const Color& c : img.pixels) sum += c.luminance();
  return sum / double(img.pixels.size());
}

void expectTerm(Term term, const char* name, double maxBlockP99, double maxBlurredRel) {
  const Scene s = termScene(term);
  const Image ref = render(s, ReflectionMode::Rays);
  const Image cone = render(s, ReflectionMode::Cone);
  const StructuredError e = structuredError(cone, ref);
  const double blurredRel = e.blurredRmse / meanLuminance(ref);
  std::printf("%s: 8x8 blocks p99 %.2f %%, worst %.2f %%, blurred RMSE / mean %.4f\n", name, 100 * e.blockP99,
              100 * e.blockMax, blurredRel);
  EXPECT_LT(e.blockP99, maxBlockP99) << name;
  EXPECT_LT(blurredRel, maxBlurredRel) << name;
}

}  // namespace

TEST(ConeReflectionTerms, HighlightOfTheLightInAGlossySphereSeenInAGlossyFloor) {
  // Measured: p99 9.1 %, blurred RMSE 2.1 % of the mean (the small image's blocks hold the whole highlight); 13.0 %
  // and 3.0 % while the reflection cone's own buffer gave the light's highlight.
  expectTerm(Term::LightInGlossySphere, "light in a glossy sphere", 0.12, 0.028);
}

TEST(ConeReflectionTerms, DiffuseSphereSeenInAGlossyFloor) {
  // Measured: p99 2.5 %, blurred 0.4 % (where the sphere meets its reflection, at the shading grid's scale); 7.6 %
  // and 1.7 % while the buffer gave the light's highlight in the floor.
  expectTerm(Term::DiffuseSphere, "diffuse sphere in a glossy floor", 0.05, 0.01);
}

TEST(ConeReflectionTerms, GlossySphereSeenInAGlossySphere) {
  // Measured: p99 5.2 %, blurred 1.2 % (5.8 % and 1.2 % while the buffer gave the light's highlight).
  expectTerm(Term::GlossyInGlossy, "glossy sphere in a glossy sphere", 0.08, 0.017);
}

// Convergence: the worst 8x8 block at glossy_buffer 64 / glossy_grid 8 is at most half of that at 16 / 2
// (measured 14.1 % -> 4.3 %; one secondary cone per object stayed flat).
TEST(ConeReflectionTerms, BlockErrorFallsAsTheBufferAndGridGrow) {
  const Scene s = termScene(Term::LightInGlossySphere);
  const Image ref = render(s, ReflectionMode::Rays);
  const StructuredError small = structuredError(render(s, ReflectionMode::Cone, 16, 2), ref);
  const StructuredError large = structuredError(render(s, ReflectionMode::Cone, 64, 8), ref);
  std::printf("worst 8x8 block: %.2f %% at 16 / 2, %.2f %% at 64 / 8 (p99 %.2f / %.2f %%)\n", 100 * small.blockMax,
              100 * large.blockMax, 100 * small.blockP99, 100 * large.blockP99);
  EXPECT_LE(large.blockMax, 0.5 * small.blockMax);
}
