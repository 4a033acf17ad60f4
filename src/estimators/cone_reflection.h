#pragma once

#include <string>
#include <vector>

#include "cone/surface_buffer.h"
#include "estimators/ray_reflection.h"
#include "estimators/reflection_estimator.h"

namespace ct {

/// Tuning of the reflection cone tracer (measured choices in docs/cone-tracing.md §7).
struct ConeReflectionOptions {
  int resolution = 32;           ///< buffer N of the first-bounce cone (the factory: 3/8 of the scene's cone_buffer)
  int cells = 5;                 ///< shading grid M x M over that buffer
  int secondaryResolution = 12;  ///< buffer N of the second bounce's cones (path depth 1)
  int secondaryCells = 2;        ///< their shading grid
  int deepResolution = 8;        ///< buffer N of every cone from the third bounce on (path depth >= 2)
  int deepCells = 1;             ///< their shading grid
  double lobeMass = 0.99;        ///< share of the Phong lobe the aperture holds, when below the cap
  double maxHalfAngle = 65.0 * kPiD / 180.0;  ///< aperture cap (radians): a perspective buffer cannot reach 90 deg
  /// First bounce with a capped aperture (the cap, not lobeMass, limits it): stratified rays over the lobe outside
  /// it. Uncapped apertures, deeper cones and tailRays = 0 renormalise by the aperture's mass instead.
  int tailRays = 4;
  /// The first bounce's shading grid placed at quantiles of the lobe (ReflectionConeScratch::placeCells): 0
  /// uniform, 1 equal lobe mass per column and row; 1/4 (measured best) makes cell widths ~ density^(-1/4), the
  /// midpoint rule's optimum. Deeper grids (a few cells over a lobe widened by its region) stay uniform.
  double cellWarp = 0.25;
  /// At the first bounce, secondary cones per shading cell and object (from the cell's pixels) instead of one per
  /// object (from its shade points); deeper cones always take one per object (per cell they would grow as
  /// M^(2 depth)). At every depth each light's highlight is averaged over the pixels of the entry's cell.
  bool conePerCell = true;
  /// Past the first bounce, a reflection whose path weight (PathContext::weight times the surface's largest
  /// specular reflectance) is below this share of the pixel is estimated by MIS glossy rays (one per strategy)
  /// instead of a cone. Cones branch into one secondary cone per glossy object seen, so where glossy surfaces
  /// see each other their number grows geometrically with max_depth; with the threshold it grows at most
  /// linearly. The ray estimate is unbiased: the threshold adds noise only to terms worth less than this
  /// share, never bias. 0 keeps cones at every depth.
  double minPathWeight = 1e-3;
  /// A cone past the first bounce whose path weight (as minPathWeight's) exceeds this share of the pixel gets one
  /// more cell per side than its depth's grid (never more than the first bounce's): its shade points' error reaches
  /// the pixel in proportion to that weight, so the cones that carry most get the finer grid. fromSettings: a
  /// quarter of an average first-bounce cell's share, 1 / (4 M^2) with M the first grid (0.01 at M = 5; measured
  /// choice, docs/cone-tracing.md §7, seventh round), so that it falls as glossy_grid grows (below minPathWeight
  /// from M = 16 on, where every cone past the first bounce takes it). Infinity keeps every depth's grid.
  double finerGridWeight = 0.01;

  /// The scene's glossy_buffer N and glossy_grid M at the first bounce; deeper cones scale with them: N 3/8 and
  /// M / 2 at the second bounce, N / 4 and M / 4 from the third (N at least 8, M at least 1; 32 / 4 -> 12 / 2,
  /// 8 / 1). Without glossy_buffer, 3/8 of the shadow buffer's N (default 64 -> 24, at least 8): the lobe
  /// weighting smooths the reflection buffer's discretisation, where the shadow buffer's coverage fraction is the
  /// answer itself (measured choice: docs/cone-tracing.md §7, fourth round).
  static ConeReflectionOptions fromSettings(const RenderSettings& settings);
};

/// Statistics of a glossy region seen in a cone buffer: the basis of its secondary cone (paper §5.1).
struct GlossyRegion {
  double weight = 0;  ///< sum of the lobe weights of its pixels
  Vec3d origin;       ///< first point seen (positions are accumulated relative to it)
  Vec3d sumP;         ///< sum w (p - origin)
  double sumP2 = 0;   ///< sum w |p - origin|^2
  Vec3d sumR;         ///< sum w r, r the unit mirror direction at the pixel's point
  Vec3d sumN;         ///< sum w ng (facing the viewer)
  void add(double w, const Vec3& p, const Vec3& r, const Vec3& ng);
};

/// The secondary cone of a region and the effective lobe its buffer is weighted by.
struct SecondaryCone {
  Cone cone;
  double exponent = 0;   ///< effective Phong exponent e' (the seen lobe widened by the region's spread)
  double halfAngle = 0;  ///< aperture (radians), <= the cap
  double rmsSpread = 0;  ///< rms angle (radians) of the region's mirror directions about the axis
  Vec3 normal;           ///< mean geometric normal: directions below it bring 0
};

/// §5.1 One secondary cone for a region: axis = the weighted mean mirror direction; its rms angular spread rho
/// (from |mean r| = E[cos], rho^2 ~ 2 (1 - |mean r|)) combines with the seen material's lobe as Gaussians do
/// (Phong cos^e ~ exp(-e theta^2 / 2), per-axis variance 1/e): 1/e' = 1/e + rho^2 / 2. A flat region's mirror
/// directions spread exactly as its view directions do; a convex one's spread more (normals vary): both enter
/// through rho. Aperture = the half-angle holding `lobeMass` of the e' lobe, capped; start disc = the region's
/// rms footprint (times sqrt 2, the radius of a uniform disc with that rms), pushed off along the mean normal.
SecondaryCone makeSecondaryCone(const GlossyRegion& region, double exponent, const ConeReflectionOptions& options);

/// Half-angle (radians) holding `mass` of the normalized Phong lobe of exponent e (double precision).
double phongHalfAngle(double exponent, double mass);

/// Per thread and recursion level: the buffer and working arrays of one reflection cone, and the gather's stages
/// that work on them alone (each testable on a hand-drawn buffer).
struct ReflectionConeScratch {
  explicit ReflectionConeScratch(int resolution, size_t objects);

  /// The horizon of the reflecting surface (unit geometric normal `normal`) in the buffer, for the lobe table
  /// `lobe` with row prefix sums `prefix`: per row the span [aboveLo, aboveHi) of disc pixels whose centre is above
  /// it; their lobe mass `aboveTotal`; `scale` = (lobe x pixel area above the line) / aboveTotal, the area from a
  /// linear ramp of the line's signed distance across each pixel.
  struct Horizon {
    double aboveTotal = 0, scale = 1;
  };
  Horizon findHorizon(const float* lobe, const double* prefix, const Vec3& normal);

  /// One shading cell: pixels [i0, i1) x [j0, j1).
  struct Cell {
    int i0, i1, j0, j1;
    uint32_t index;
  };
  /// The M x M grid's pixel edges `cellX`, `cellY` (M + 1 each, 0 .. N, strictly increasing; findHorizon run):
  /// uniform for warp 0 and for M < 3; else at the quantiles k / M of the above-horizon weights' column and row
  /// marginals, each raised to the power `warp` (1: equal lobe mass per column and per row), so that the heavy
  /// middle of the lobe gets small cells and the light rim large ones.
  void placeCells(const float* W, int M, double warp);
  /// Cell `index` (cj M + ci) of the grid placeCells laid out.
  Cell cellAt(uint32_t index) const;
  /// The per-cell sums over the M x M grid for lobe weights W (itemObject and lightWeight set up, findHorizon
  /// run; the grid placed by placeCells(W, M, warp)): `entries` (one per object and cell, with its weight,
  /// centroid and chosen pixel), `lightWeight`, and `backgroundWeight` = aboveTotal less what the covered pixels
  /// took.
  void sumCells(const float* W, int M, double aboveTotal, double warp = 0);
  /// Stages of sumCells for one cell: runs of one item summed per row; the light's area share of the pixels its
  /// outline crosses moved from what is behind; the shade pixel of each entry (the centroid's own pixel when it
  /// shows the object, else the nearest that does: the midpoint rule).
  void sumRuns(const float* W, const Cell& c);
  void moveOutlineShares(const float* W, const Cell& c);
  void choosePixels(const float* W, const Cell& c, size_t first);

  /// itemObject value of lights: kLightItem + light index (the surface item's own numbering).
  static constexpr uint32_t kLightItem = SurfaceItem::kLightBit;

  SurfaceBuffer buffer;
  std::vector<float> lobe;      ///< lobe table of a secondary cone
  std::vector<double> lobePrefix;  ///< its row prefix sums
  PhongLobeLayout lobeLayout;   ///< fills `lobe`
  std::vector<int> aboveLo, aboveHi;  ///< per row: the disc's pixels above the reflecting surface
  std::vector<int> cellX, cellY;      ///< the shading grid's pixel edges (placeCells)
  std::vector<double> marginal;       ///< placeCells' working marginal
  std::vector<uint32_t> itemObject;  ///< buffer item -> object index (lights: 0x80000000 + light index)
  std::vector<double> lightWeight;   ///< per light: the weight of its pixels (left out: the shade point adds its highlight)
  double backgroundWeight = 0;       ///< the weight of the background's pixels
  std::vector<int> entryOf;     ///< object -> entry in the current cell (-1)
  std::vector<int> regionOf;    ///< object -> glossy region (-1)
  std::vector<double> objectWeight;  ///< object -> the summed weight of its entries (0 between uses)
  /// One surface in one shading cell: the sum of its pixels' weights, their weighted centroid (pixel units) and
  /// the shading point at its representative pixel.
  struct Entry {
    uint32_t object = 0, cell = 0;
    double w = 0, ci = 0, cj = 0;
    int pi = -1, pj = -1;  ///< the shade pixel (choosePixels; -1: none)
    bool valid = false;
    ShadingPoint sp;
  };
  std::vector<Entry> entries;
  std::vector<GlossyRegion> regions;
  std::vector<Color> regionIncoming;
  std::vector<uint32_t> regionObject;
  std::vector<int> regionSide;     ///< per region: the winding side its first shade point is seen from
  std::vector<float> regionFootprint;  ///< per region: its first shade point's footprint (its secondary cone's start)
  std::vector<int> regionOfEntry;  ///< entry -> its secondary cone's region (-1)
  std::vector<double> entryLightMass;  ///< entry x light: the lobe's mass over the light's cap, averaged
  /// entry x light: the lobe its highlight's visibility is weighed with (mean mirror direction, widened exponent)
  std::vector<HighlightLobe> entryLightLobe;
};

/// reflections: "cone" (paper §5): one reflection cone about the mirror direction whose aperture holds the Phong
/// lobe; the colour cone buffer (SurfaceBuffer) finds what it sees; emitters and the background are summed exactly
/// per pixel with the lobe weights; surfaces are shaded once per shading cell (an M x M grid) and object, at the
/// pixel nearest their weighted centroid (midpoint rule), with the scene's shadow mode; glossy surfaces seen get
/// one secondary cone per object (makeSecondaryCone) whose result is their specular term. Area lights are drawn
/// (they hide what lies behind them) but never summed: their highlights are the lobe's exact mass over each light
/// times its lobe-weighted visible share, added by Integrator::shade (leavesHighlights).
/// Truncation: the buffer's weights sum to the exact lobe mass inside the aperture. Where the cap truncates the
/// aperture at the first bounce (exponents below ~8 at the defaults), the lobe outside it is estimated with a few
/// stratified rays from the lobe restricted to larger angles (unbiased). Elsewhere the result is divided by the
/// aperture's mass (>= 0.99): it gives the 1 % tail the in-aperture mean, at most 1 % of the local contrast, and
/// costs nothing, where tail rays cost a full shade each (measured: 40 % of the render time for 2 % less RMSE).
class ConeReflectionEstimator final : public ReflectionEstimator {
 public:
  ConeReflectionEstimator(const SceneAccess& access, const RenderSettings& settings,
                          const ConeReflectionOptions& options = {});
  Color incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                 ThreadScratch& scratch) const override;
  /// True wherever incoming() gathers a cone: every cone leaves the lights' highlights to the caller.
  bool leavesHighlights(const ShadingPoint& sp, const PathContext& path) const override { return gathers(sp, path); }

  /// What the debug view reports about one cone.
  struct Debug {
    const SurfaceBuffer* buffer = nullptr;  ///< the first-bounce buffer (valid until the scratch is reused)
    std::vector<float> weights;             ///< its effective weights
    Cone cone;
    double apertureMass = 0;  ///< lobe mass inside the aperture
    Color inAperture, tail;   ///< the two parts of the result
    int shadePoints = 0;
    int cells = 1;  ///< M of the first buffer
    std::vector<int> cellX, cellY;  ///< its grid's pixel edges (ReflectionConeScratch::placeCells)
    /// The cell (cj M + ci) holding pixel (i, j).
    uint32_t cellOf(int i, int j) const;
    struct Shaded {
      uint32_t cell, object;
      Color radiance;
    };
    std::vector<Shaded> shaded;  ///< radiance of every shade point of the first buffer
    std::vector<std::string> secondaries;  ///< one line per secondary cone spawned by the first buffer
  };
  /// incoming() for a glossy sp at path depth 0, filling `debug`.
  Color incomingDebug(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                      ThreadScratch& scratch, Debug& debug) const;

  const ConeReflectionOptions& options() const { return m_options; }

 private:
  struct Table {
    double spread = 0, mass = 0;
    /// N x N lobe weights and their row prefix sums at the resolution of each depth class (0, 1, >= 2).
    std::vector<float> lobe[3];
    std::vector<double> prefix[3];
  };
  struct Gather;
  /// Whether incoming() traces a cone at sp (a glossy lobe, a cone BVH, a path weight worth it) rather than rays.
  bool gathers(const ShadingPoint& sp, const PathContext& path) const;
  Color incomingImpl(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                     ThreadScratch& scratch, Debug* debug) const;
  /// One cone's result: draw, findHorizon, mapItems, sumCells, makeShadePoints, emitters and background,
  /// secondaryCones, shadeEntries; scaled by the horizon and, when asked, renormalised by the aperture's mass.
  Color gather(const Gather& g, const Integrator& integrator, const PathContext& path, ThreadScratch& scratch,
               Debug* debug) const;
  /// Draws everything the cone sees (depth test): the unbounded shapes, the cone BVH's primitives, the lights.
  void draw(const Gather& g, SurfaceBuffer& B, ThreadScratch& scratch) const;
  /// The buffer's items -> object index, or kLightItem + light index; zeroes the lights' weights.
  void mapItems(ReflectionConeScratch& L) const;
  /// The shading point of each entry's chosen pixel (valid = false where it has none), its footprint the width of
  /// one of the M x M shading cells at the hit plus `footprint`, the width of the surface the cone starts from.
  void makeShadePoints(ReflectionConeScratch& L, float footprint) const;
  /// The glossy regions of the cone's entries (per shading cell at the first bounce, else per object), with each
  /// entry's highlight (entryHighlight); regions whose path weight falls below minPathWeight are left out.
  void collectRegions(const Gather& g, double entryScale, ReflectionConeScratch& L, int depth) const;
  /// The share of the pixel a region of lobe weight `regionWeight` on `object` carries, times its specular
  /// reflectance: what minPathWeight is compared with.
  double regionPathWeight(const Gather& g, double entryScale, double regionWeight, uint32_t object) const;
  /// §5.1 One secondary cone per glossy region (collectRegions): regionIncoming / regionOf for shadeEntries.
  /// entryScale: an entry weight's factor in the cone's result (the horizon scale, over the mass if renormalised).
  void secondaryCones(const Gather& g, double entryScale, ReflectionConeScratch& L, const Integrator& integrator,
                      const PathContext& path, ThreadScratch& scratch, Debug* debug) const;
  /// Sum of the entries' radiance times their weights (glossy ones with their secondary cone's preset).
  Color shadeEntries(const Gather& g, double entryScale, const ReflectionConeScratch& L, bool deeper,
                     const Integrator& integrator, const PathContext& path, ThreadScratch& scratch,
                     Debug* debug) const;
  /// visit(w, p, r, ng) for each pixel of the entry's cell that shows its object above the horizon: its weight,
  /// point, mirror direction and geometric normal (facing the viewer).
  template <typename Visit>
  void forEachEntryPixel(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en, const float* W,
                         const Visit& visit) const;
  /// Per light, the lobe's mass over its cap averaged with the weights over the entry's pixels (at its shade point
  /// when it has none), into lightMass, and the lobe that weighs the highlight's visibility into lightLobe: about
  /// the pixels' mirror directions averaged with weight times mass, its exponent widened by their spread as a
  /// secondary cone's is. In the same pass, when `region` is given, the entry's glossy region (the lobe-weighted
  /// points, mirror directions and normals of its pixels) for its secondary cone.
  void entryHighlight(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en, const float* W,
                      double* lightMass, HighlightLobe* lightLobe, GlossyRegion* region = nullptr) const;
  ReflectionConeScratch& level(ThreadScratch& scratch, int depth) const;
  /// Depth class of a cone at path depth d (0, 1 or 2 = the third bounce on) and its buffer N and grid M.
  static int depthClass(int depth) { return std::min(depth, 2); }
  int resolutionAt(int depth) const;
  int cellsAt(int depth) const;
  /// The grid M of a cone at path depth `depth` carrying path weight `weight`: cellsAt(depth), one more past the
  /// first bounce above finerGridWeight (at most the first bounce's grid and the buffer's side).
  int cellsFor(int depth, double weight) const;
  /// The surface a buffer pixel shows (Shape::pointHit at its point); false for the background and emitters.
  bool pixelHit(const SurfaceBuffer& b, int i, int j, SurfaceHit& hit) const;

  SceneAccess m_access;
  RenderSettings m_settings;
  ConeReflectionOptions m_options;
  std::vector<Table> m_tables;  ///< per material (empty for non-glossy ones)
  RayReflectionEstimator m_rays;  ///< for paths below minPathWeight
  size_t m_objects = 0;
};

}  // namespace ct
