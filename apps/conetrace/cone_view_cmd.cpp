// `conetrace cone-view SCENE.json --pixel X Y -o OUT.png`: the cone buffers of one pixel's primary hit.
#include <fmt/core.h>

#include <algorithm>
#include <optional>

#include "accel/cone_bvh.h"
#include "cone/cone_buffer.h"
#include "cone/cone_debug.h"
#include "commands.h"
#include "estimators/cone_reflection.h"
#include "estimators/cone_shadow.h"
#include "render/integrator.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "render/camera.h"
#include "scene/scene_json.h"

namespace ct::app {
namespace {

struct ConeViewArgs {
  std::string scene;
  std::vector<int> pixel;
  std::string output;
  int light = 0;
  std::optional<int> coneBuffer, glossyBuffer, glossyGrid;
  std::optional<std::string> coneSilhouettes;
  int magnify = 8;
};

std::string vec(const Vec3& v) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", v.x, v.y, v.z); }

/// OUT.png -> OUT-<tag>.png (the same extension).
std::string sibling(const std::string& out, const std::string& tag) {
  const size_t dot = out.find_last_of('.');
  return out.substr(0, dot) + "-" + tag + out.substr(dot);
}

/// The reflection cone buffer of a glossy primary hit: colour (what each pixel brings, dimmed where the lobe
/// weight is 0 below the surface) and depth (near white to far dark, background black), plus the secondary cones.
/// Both images are added to `outputs`; returns the line to print once they are written.
std::string addReflectionViews(const Scene& scene, const SceneAccess& access, const ShadingPoint& sp, int magnify,
                               const std::string& output, OutputFiles& outputs) {
  RenderSettings settings = scene.render;
  settings.reflections = ReflectionMode::Cone;
  const Integrator integrator(access, settings);
  // The render's own reflection cones: buffer, grid and the deeper levels from the same settings.
  const ConeReflectionEstimator estimator(access, settings, ConeReflectionOptions::fromSettings(settings));
  ThreadScratch scratch;
  const Sampler sampler(settings.seed, 0, 0, 0);
  const PathContext path{&sampler, 0, 0};
  ConeReflectionEstimator::Debug dbg;
  const Color in = estimator.incomingDebug(sp, integrator, path, scratch, dbg);
  const SurfaceBuffer& b = *dbg.buffer;
  const int n = b.resolution(), m = std::max(1, magnify);
  fmt::print("reflection cone: axis {}, half-angle {:.3f} deg (exponent {:g}), buffer {}x{}, lobe mass inside {:.5f}\n",
             vec(dbg.cone.axis), dbg.cone.halfAngle() * 180 / kPi, access.material(sp).specularLobe().exponent, n, n,
             dbg.apertureMass);
  fmt::print("  {} shade points in {}x{} cells; incoming ({:.5f}, {:.5f}, {:.5f}) = aperture ({:.5f}, {:.5f}, {:.5f})"
             " + tail rays ({:.5f}, {:.5f}, {:.5f})\n",
             dbg.shadePoints, dbg.cells, dbg.cells, in.r, in.g, in.b, dbg.inAperture.r, dbg.inAperture.g,
             dbg.inAperture.b, dbg.tail.r, dbg.tail.g, dbg.tail.b);
  // The lights are not in the cone's result: the shade point adds their exact highlights.
  const double e = access.material(sp).specularLobe().exponent;
  for (uint32_t k = 0; k < scene.lights.size(); ++k) {
    const double mass = access.light(k).lobeMass(sp.p, mirrorDirection(sp), sp.ng, e);
    if (!(mass > 0)) continue;
    const Color h = access.light(k).radiance() * float(mass);
    fmt::print("  light {}: highlight lobe mass {:.5f}, unshadowed ({:.5f}, {:.5f}, {:.5f}), added at shading times "
               "its visible share\n", k, mass, h.r, h.g, h.b);
  }
  fmt::print("  {} secondary cones{}\n", dbg.secondaries.size(), dbg.secondaries.empty() ? "" : ":");
  for (const std::string& line : dbg.secondaries) fmt::print("    {}\n", line);
  Image colour(n * m, n * m), depth(n * m, n * m);
  float zMin = INFINITY, zMax = 0;
  for (int j = 0; j < n; ++j)
    for (int i = b.discBegin(j); i < b.discEnd(j); ++i)
      if (std::isfinite(b.depthAt(i, j))) {
        zMin = std::min(zMin, b.depthAt(i, j));
        zMax = std::max(zMax, b.depthAt(i, j));
      }
  for (int j = 0; j < n; ++j) {
    const int row = n - 1 - j;  // buffer row 0 is the bottom
    for (int i = 0; i < n; ++i) {
      Color c(0.02f), d(0.02f);
      if (i >= b.discBegin(j) && i < b.discEnd(j)) {
        const uint32_t id = b.itemAt(i, j);
        if (id == SurfaceBuffer::kBackground) {
          c = scene.background;
          d = Color(0);
        } else {
          const SurfaceItem& it = b.item(id);
          if (it.isLight()) {
            c = access.light(it.lightIndex()).radiance();
          } else {
            const uint32_t cell = dbg.cellOf(i, j);
            c = Color(1, 0, 1);  // not shaded (weight 0)
            for (const auto& s : dbg.shaded)
              if (s.cell == cell && s.object == it.object) c = s.radiance;
          }
          const float z = b.depthAt(i, j);
          const float t = zMax > zMin ? std::log(z / zMin) / std::log(zMax / zMin) : 0.0f;
          d = Color(1.0f - 0.85f * t);
        }
        if (dbg.weights[size_t(j) * n + i] <= 0) c = c * 0.25f;  // below the surface: brings 0
      }
      for (int y = 0; y < m; ++y)
        for (int x = 0; x < m; ++x) {
          colour.at(i * m + x, row * m + y) = c;
          depth.at(i * m + x, row * m + y) = d;
        }
    }
  }
  const std::string cPath = sibling(output, "reflection"), dPath = sibling(output, "depth");
  outputs.add(cPath, encodeImage(cPath, colour));
  outputs.add(dPath, encodeImage(dPath, depth));
  return fmt::format("wrote {} and {} (depth {:.4g} .. {:.4g}, log scale)", cPath, dPath, zMin, zMax);
}

/// Writes OUT (the shadow buffer), OUT-silhouettes (its silhouette edges in red, when any were drawn) and, for a
/// glossy hit, the reflection views, all or none (one OutputFiles set); exit 1 with the reason when any fails.
int writeConeViews(const ConeViewArgs& a, const ConeBuffer& buffer,
                   const std::vector<ConeShadowEstimator::DrawnPrimitive>& drawn, const Scene& scene,
                   const SceneAccess& access, const ShadingPoint& sp) {
  try {
    OutputFiles outputs;
    std::vector<std::string> wrote;
    Image img = shadowBufferImage(buffer, a.magnify);
    outputs.add(a.output, encodeImage(a.output, img));
    wrote.push_back(fmt::format("wrote {} ({}x magnified)", a.output, a.magnify));
    if (std::any_of(drawn.begin(), drawn.end(), [](const auto& d) { return d.isEdge; })) {
      for (const auto& d : drawn)
        if (d.isEdge) drawViewSegment(img, buffer.view(), a.magnify, d.a, d.b, Color(1.0f, 0.15f, 0.1f));
      const std::string silhouettePath = sibling(a.output, "silhouettes");
      outputs.add(silhouettePath, encodeImage(silhouettePath, img));
      wrote.push_back(fmt::format("wrote {} (the silhouette edges drawn, in red)", silhouettePath));
    }
    if (access.material(sp).specularLobe().isGlossy())
      wrote.push_back(addReflectionViews(scene, access, sp, a.magnify, a.output, outputs));
    outputs.commit();
    for (const std::string& line : wrote) fmt::print("{}\n", line);
  } catch (const std::exception& e) {
    fmt::print(stderr, "conetrace cone-view: {}\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

int runConeView(const ConeViewArgs& a) {
  Scene scene;
  try {
    scene = loadSceneOrGltfFile(a.scene);
  } catch (const SceneError& e) {
    fmt::print(stderr, "conetrace cone-view: {}\n", e.what());
    return kExitBadInput;
  }
  const int W = scene.render.width, H = scene.render.height;
  const int px = a.pixel[0], py = a.pixel[1];
  if (px < 0 || px >= W || py < 0 || py >= H) {
    fmt::print(stderr, "conetrace cone-view: --pixel {} {} is outside the {}x{} image\n", px, py, W, H);
    return kExitBadInput;
  }
  if (a.light < 0 || a.light >= static_cast<int>(scene.lights.size()) || makeLight(scene.lights[a.light])->isDelta()) {
    fmt::print(stderr, "conetrace cone-view: --light {}: the scene has no area light with that index\n", a.light);
    return kExitBadInput;
  }
  if (!isSupportedImageExtension(a.output)) {
    fmt::print(stderr, "conetrace cone-view: cannot write '{}': the output must end in .png or .exr\n", a.output);
    return kExitBadInput;
  }
  // The flags as render takes them: the reflection view's buffer and grid follow from the same settings.
  if (a.coneBuffer) scene.render.coneBuffer = *a.coneBuffer;
  if (a.glossyBuffer) scene.render.glossyBuffer = *a.glossyBuffer;
  if (a.glossyGrid) scene.render.glossyGrid = *a.glossyGrid;
  const int resolution = scene.render.coneBuffer;

  const RayAccel rays(scene);
  const ConeBvh cones(rays.shapes(), ConeBvhOptions{});
  const SceneAccess access{scene, rays, &cones};
  const PinholeCamera camera(scene.camera, W, H);
  // The render's primary ray at the pixel's centre (spp 1 footprint: the reflection view filters textures as the
  // render does).
  Ray ray = camera.generateRay(px + 0.5f, py + 0.5f);
  ray.spread = camera.pixelSpread() / std::sqrt(float(std::max(1, scene.render.spp)));
  SurfaceHit hit;
  if (!rays.intersect(ray, hit)) {
    fmt::print(stderr, "conetrace cone-view: pixel ({}, {}) sees the background: there is no shading point\n", px, py);
    return kExitFailure;
  }
  if (hit.light) {
    fmt::print(stderr, "conetrace cone-view: pixel ({}, {}) sees light {} itself: there is no shading point\n", px,
               py, hit.geom);
    return kExitFailure;
  }
  const ShadingPoint sp = makeShadingPoint(hit, ray.dir, ray.widthAt(hit.t));
  const LightSource& light = access.light(a.light);
  fmt::print("pixel ({}, {}): hit at {} t = {:.5g}, geometric normal {}\n", px, py, vec(sp.p), hit.t, vec(sp.ng));
  if (light.contains(sp.spawn) || !light.boundingCone(sp.spawn)) {
    fmt::print(stderr, "conetrace cone-view: the shading point lies inside light {} or no single cone holds it\n", a.light);
    return kExitFailure;
  }

  const ConeSilhouettes silhouettes =
      a.coneSilhouettes ? *parseConeSilhouettes(*a.coneSilhouettes) : scene.render.coneSilhouettes;
  const ConeShadowEstimator estimator(access, resolution, silhouettes);
  ConeBuffer buffer(resolution);
  std::vector<ConeShadowEstimator::DrawnPrimitive> drawn;
  const ConeShadowEstimator::Result r = estimator.traceInto(sp, light, buffer, LightQuery{true, std::nullopt}, &drawn, nullptr);
  const Cone cone = *light.boundingCone(sp.spawn);
  fmt::print("shadow cone to light {}: origin {}, axis {}, spread h = {:.6g} (half-angle {:.4g} deg), "
             "t in [{:.3g}, {:.5g}]\n",
             a.light, vec(cone.origin), vec(cone.axis), cone.spread, cone.halfAngle() * 180 / kPi,
             0.25f * spawnOffset(sp.p), cone.tMax);
  fmt::print("buffer {}x{}: {} light pixels, {} covered\n", resolution, resolution, buffer.lightPixels(),
             buffer.coveredPixels());
  const size_t edges = std::count_if(drawn.begin(), drawn.end(), [](const auto& d) { return d.isEdge; });
  fmt::print("drew {} primitives and {} silhouette edges{}\n", drawn.size() - edges, edges,
             buffer.isFull() ? " (stopped: buffer full)" : "");
  for (const auto& d : drawn)
    fmt::print("  {}{}\n", d.what, d.covered ? "" : d.isEdge ? "  (the edges' fill covered nothing new)" : "  (covered nothing new)");
  fmt::print("visible fraction {:.6f}; cosine-weighted visible share {:.6f}{}\n", r.visibleFraction,
             r.visibleCosine, r.horizonCut ? " (the receiver's horizon cuts the light)" : "");
  return writeConeViews(a, buffer, drawn, scene, access, sp);
}

}  // namespace

void registerConeView(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<ConeViewArgs>();
  CLI::App* cmd = app.add_subcommand("cone-view", "Show the cone buffer of one pixel's primary hit (debug view)");
  cmd->add_option("scene", args->scene, "Scene file (JSON), or a glTF file (.gltf, .glb)")->required();
  cmd->add_option("--pixel", args->pixel, "Pixel column and row (X Y), from the top-left")->expected(2)->required();
  cmd->add_option("-o,--output", args->output, "Image of the shadow cone buffer (.png or .exr)")->required();
  cmd->add_option("--light", args->light, "Which sphere light (index in `lights`)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--cone-buffer", args->coneBuffer, "Buffer resolution N")->check(CLI::Range(4, 256));
  addGlossyConeOptions(cmd, args->glossyBuffer, args->glossyGrid);
  cmd->add_option("--cone-silhouettes", args->coneSilhouettes,
                  "How the shadow cone draws meshes: silhouette edges (on), triangles (off) or auto")
      ->check(CLI::IsMember(coneSilhouettesNames()));
  cmd->add_option("--magnify", args->magnify, "Image pixels per buffer pixel")->check(CLI::Range(1, 64));
  cmd->callback([&action, args] { action = [args] { return runConeView(*args); }; });
}

}  // namespace ct::app
