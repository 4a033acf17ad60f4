// reflections: "cone" — the reflection cone tracer (paper §5, §5.1). See cone_reflection.h and
// docs/cone-tracing.md §7 for the design and the measured choices.
#include "estimators/cone_reflection.h"

#include <algorithm>

#include <fmt/core.h>

#include "accel/cone_bvh.h"
#include "shapes/primitive_draw.h"
#include "core/point_sets.h"
#include "render/integrator.h"

namespace ct {
namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 toF(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }

/// Path-tree branches of a cone's children: shading cells, secondary regions and tail rays never collide.
constexpr uint64_t kBranchRegion = uint64_t(1) << 40;
constexpr uint64_t kBranchTail = uint64_t(2) << 40;

/// Row prefix sums of an N x N table: out[j (N+1) + i] = sum of w[j N + k] for k < i.
void rowPrefixSums(const float* w, int n, double* out) {
  for (int j = 0; j < n; ++j) {
    double* row = out + size_t(j) * (n + 1);
    row[0] = 0;
    for (int i = 0; i < n; ++i) row[i + 1] = row[i] + w[size_t(j) * n + i];
  }
}

}  // namespace

ConeReflectionOptions ConeReflectionOptions::fromSettings(const RenderSettings& settings) {
  ConeReflectionOptions o;
  o.resolution = settings.glossyBuffer.value_or(std::max(8, settings.coneBuffer * 3 / 8));
  o.cells = settings.glossyGrid;
  o.secondaryResolution = std::max(8, (o.resolution * 3 + 4) / 8);
  o.secondaryCells = std::max(1, o.cells / 2);
  o.deepResolution = std::max(8, o.resolution / 4);
  o.deepCells = std::max(1, o.cells / 4);
  const double firstCells = std::min(o.cells, o.resolution);  // the first grid as gather clamps it
  o.finerGridWeight = 0.25 / (firstCells * firstCells);
  return o;
}

double phongHalfAngle(double exponent, double mass) {
  if (mass <= 0) return 0;
  if (mass >= 1) return 0.5 * kPiD;
  // cos a = (1 - m)^(1/(e+1)); a = 2 asin(sqrt((1 - cos a) / 2)) stays accurate for tiny a.
  const double oneMinusCos = -std::expm1(std::log1p(-mass) / (exponent + 1));
  return 2 * std::asin(std::sqrt(0.5 * oneMinusCos));
}

void GlossyRegion::add(double w, const Vec3& p, const Vec3& r, const Vec3& ng) {
  if (weight == 0) origin = toD(p);
  const Vec3d d = toD(p) - origin;
  weight += w;
  sumP = sumP + d * w;
  sumP2 += w * dot(d, d);
  sumR = sumR + toD(r) * w;
  sumN = sumN + toD(ng) * w;
}

namespace {

/// rho^2 = E[angle^2] ~ 2 (1 - E[cos]) of unit directions whose mean has length `meanLength` (= E[cos] about their
/// mean axis): their squared angular spread.
double squaredSpread(double meanLength) { return 2 * (1 - std::min(1.0, meanLength)); }

/// The Phong lobe of exponent e seen over directions of squared spread rho2, widened as Gaussians combine
/// (cos^e ~ exp(-e theta^2 / 2), per-axis variance 1/e): 1/e' = 1/e + rho^2 / 2.
double widenedExponent(double e, double rho2) { return 1.0 / (1.0 / e + 0.5 * rho2); }

}  // namespace

SecondaryCone makeSecondaryCone(const GlossyRegion& region, double exponent, const ConeReflectionOptions& o) {
  SecondaryCone s;
  const double w = region.weight;
  const Vec3d meanR = region.sumR * (1.0 / w);
  const Vec3d axis = meanR * (1.0 / length(meanR));
  const double rho2 = squaredSpread(length(meanR));
  s.rmsSpread = std::sqrt(rho2);
  s.exponent = widenedExponent(exponent, rho2);
  s.halfAngle = std::min(phongHalfAngle(s.exponent, o.lobeMass), o.maxHalfAngle);
  const Vec3d c = region.origin + region.sumP * (1.0 / w);
  const Vec3d cRel = region.sumP * (1.0 / w);
  const double var = std::max(0.0, region.sumP2 / w - dot(cRel, cRel));
  const double r0 = std::sqrt(2 * var);
  const Vec3d n = normalize(region.sumN);
  s.normal = toF(n);
  const Vec3 cf = toF(c);
  const Vec3 start = cf + s.normal * spawnOffset(cf);
  const float spread = static_cast<float>(std::tan(s.halfAngle));
  s.cone = Cone::fromDisc(start, toF(axis), spread, std::max(static_cast<float>(r0), 0.25f * spawnOffset(cf)),
                          INFINITY);
  return s;
}

ReflectionConeScratch::ReflectionConeScratch(int resolution, size_t objects)
    : buffer(resolution),
      lobe(size_t(buffer.resolution()) * buffer.resolution()),
      lobePrefix(size_t(buffer.resolution() + 1) * buffer.resolution()),
      lobeLayout(buffer.resolution()),
      aboveLo(buffer.resolution()),
      aboveHi(buffer.resolution()),
      entryOf(objects, -1),
      regionOf(objects, -1),
      objectWeight(objects, 0.0) {
  entries.reserve(256);
  regions.reserve(16);
  regionIncoming.reserve(16);
  regionObject.reserve(16);
}

/// One cone to gather: its buffer weights, the surface below which directions bring 0, and how deep it is.
struct ConeReflectionEstimator::Gather {
  Cone cone;
  const float* lobe = nullptr;  ///< N x N lobe weights of the cone (sum = mass)
  const double* prefix = nullptr;  ///< their row prefix sums (rowPrefixSums)
  double mass = 1;              ///< sum of the lobe weights
  Vec3 normal;                  ///< unit geometric normal of the reflecting surface (facing the viewer)
  int cells = 1;
  int64_t exclude = -1;         ///< object not drawn (a reflector that cannot see itself: Shape::seesItself)
  /// The object a secondary cone starts from and sees (-1: none) and the side of its winding (+1 front, -1 back)
  /// the cone's region was seen from: it is drawn with that ownSide (Shape::drawSurface).
  int64_t ownObject = -1;
  int ownSide = 0;
  bool renormalize = false;
  double weight = 1;            ///< the pixel share its result carries (path weight times specular reflectance)
  /// Width of the surface the cone gathers for (the pixel's footprint at the first bounce, its region's first shade
  /// point's after): a ray that wide filters the textures it meets over it, beside its own spread (Ray::widthAt).
  float footprint = 0;
};

ConeReflectionEstimator::ConeReflectionEstimator(const SceneAccess& access, const RenderSettings& settings,
                                                 const ConeReflectionOptions& options)
    : m_access(access), m_settings(settings), m_options(options), m_rays(access, settings.glossySamples) {
  const Scene& scene = access.scene;
  m_objects = access.shapes().size();
  // §5 The buffer weights depend only on (e, aperture, N): one table per glossy material, computed once.
  m_tables.resize(scene.materials.size());
  for (size_t m = 0; m < scene.materials.size(); ++m) {
    const SpecularLobe lobe = access.material(uint32_t(m)).specularLobe();
    if (!lobe.isGlossy()) continue;
    Table& t = m_tables[m];
    const double e = lobe.exponent;
    const double a = std::min(phongHalfAngle(e, options.lobeMass), options.maxHalfAngle);
    t.spread = std::tan(a);
    for (int d = 0; d < 3; ++d) {
      const int n = resolutionAt(d);
      t.lobe[d].resize(size_t(n) * n);
      t.prefix[d].resize(size_t(n + 1) * n);
      t.mass = phongLobeWeights(n, t.spread, e, t.lobe[d].data());
      rowPrefixSums(t.lobe[d].data(), n, t.prefix[d].data());
    }
  }
}

int ConeReflectionEstimator::resolutionAt(int depth) const {
  const int d = depthClass(depth);
  const int n = d == 0 ? m_options.resolution : d == 1 ? m_options.secondaryResolution : m_options.deepResolution;
  return std::clamp(n, SurfaceBuffer::kMinResolution, SurfaceBuffer::kMaxResolution);
}

int ConeReflectionEstimator::cellsAt(int depth) const {
  const int d = depthClass(depth);
  return d == 0 ? m_options.cells : d == 1 ? m_options.secondaryCells : m_options.deepCells;
}

int ConeReflectionEstimator::cellsFor(int depth, double weight) const {
  const int base = cellsAt(depth);
  if (depth == 0 || !(weight > m_options.finerGridWeight)) return base;
  // One more cell per side, but never a finer grid than the first bounce's, nor than the buffer's pixels.
  return std::min({base + 1, std::max(base, m_options.cells), resolutionAt(depth)});
}

ReflectionConeScratch& ConeReflectionEstimator::level(ThreadScratch& scratch, int depth) const {
  if (scratch.reflectionLevels.size() <= size_t(depth)) scratch.reflectionLevels.resize(depth + 1);
  auto& l = scratch.reflectionLevels[depth];
  const int n = resolutionAt(depth);
  if (!l || l->buffer.resolution() != n || l->entryOf.size() != m_objects)
    l = std::make_unique<ReflectionConeScratch>(n, m_objects);
  return *l;
}

namespace {

/// +1 when a triangle hit is seen from the side its winding normal (e1 x e2) faces, else -1.
int windingSide(const ShadingPoint& sp) { return dot(sp.hit.ng, sp.ng) >= 0 ? 1 : -1; }

}  // namespace

bool ConeReflectionEstimator::pixelHit(const SurfaceBuffer& b, int i, int j, SurfaceHit& hit) const {
  const uint32_t id = b.itemAt(i, j);
  if (id == SurfaceBuffer::kBackground) return false;
  const SurfaceItem& it = b.item(id);
  if (it.isLight()) return false;
  hit.shape = &m_access.shape(it.object);
  hit.light = false;
  hit.geom = it.object;
  hit.t = b.depthAt(i, j);
  hit.shape->pointHit(b.pointAt(i, j), it.prim, hit);
  return true;
}

void ConeReflectionEstimator::draw(const Gather& g, SurfaceBuffer& B, ThreadScratch& scratch) const {
  const ShapeList& shapes = m_access.shapes();
  B.reset(g.cone);
  const auto sideOf = [&](uint32_t object) { return g.ownObject == int64_t(object) ? g.ownSide : 0; };
  for (const uint32_t k : m_access.unboundedShapes()) {
    if (g.exclude == int64_t(k)) continue;
    if (shapes[k]->drawSurface(0, g.cone, B, {k, 0}, sideOf(k))) ++scratch.counters.conePrimitives;
  }
  m_access.cones->query(g.cone, [&](const ConePrimitive& p) {
    if (g.exclude == int64_t(p.object)) return;
    if (drawPrimitiveSurface(p, shapes, g.cone, B, sideOf(p.object))) ++scratch.counters.conePrimitives;
  });
  for (uint32_t k = 0; k < m_access.scene.lights.size(); ++k)
    m_access.light(k).drawEmitter(g.cone, B, SurfaceItem::ofLight(k));
}

ReflectionConeScratch::Horizon ReflectionConeScratch::findHorizon(const float* lobe, const double* prefix,
                                                                  const Vec3& normal) {
  const SurfaceBuffer& B = buffer;
  const int N = B.resolution();
  // n.w for w = (2hX, 2hY, 1) is affine in the image, gv = nl.x 2h X + nl.y 2h Y + nl.z, so per row the pixels
  // above the horizon (gv > 0) are one span [aboveLo, aboveHi) of the disc's.
  const ConeView& view = B.view();
  const Vec3d nl = view.dirToLocal(normal);
  const double twoH = 2 * view.spread();
  const double gx = nl.x * twoH / N, gy = nl.y * twoH / N;
  const double halfWidth = 0.5 * (std::fabs(gx) + std::fabs(gy));
  // Disc pixel centres have |(X, Y)| <= 1/2, so gv >= nl.z - h |nl.xy| there: when that clears the ramp's
  // half-width every disc pixel is wholly above the horizon and the lobe table is the weight table as it is.
  const bool crosses = nl.z - 0.5 * twoH * std::hypot(nl.x, nl.y) - halfWidth <= 0;
  // The horizon is a line of the image; point-sampling it at pixel centres errs by up to half a pixel row of
  // lobe mass (5 % at N = 32 for grazing views). So the above-horizon weights are scaled by
  // (sum of lobe x pixel area above the line) / (sum of lobe over pixels whose centre is above), the area from a
  // linear ramp of the line's signed distance across the pixel: the mass is right, the content the centres'.
  // Only pixels within the ramp's half-width of the line differ between the two sums.
  Horizon h;
  double covered = 0;
  for (int j = 0; j < N; ++j) {
    int lo = B.discBegin(j), hi = B.discEnd(j);
    if (crosses && lo < hi) {
      const double row = nl.y * twoH * view.pixelCenter(j) + nl.z;
      auto gvAt = [&](int i) { return nl.x * twoH * view.pixelCenter(i) + row; };
      int bandLo = lo, bandHi = hi;
      if (nl.x != 0) {
        // gv = 0 at pixel index iStar; monotone in i: find the span exactly with the per-pixel expression.
        const double iStar = (-row / (nl.x * twoH) + 0.5) * N - 0.5;
        const double c = std::fmin(std::fmax(iStar, lo - 1.0), hi + 1.0);
        if (nl.x > 0) {
          int a = std::clamp(int(std::ceil(c)), lo, hi);
          while (a > lo && gvAt(a - 1) > 0) --a;
          while (a < hi && !(gvAt(a) > 0)) ++a;
          lo = a;
        } else {
          int e = std::clamp(int(std::floor(c)) + 1, lo, hi);
          while (e < hi && gvAt(e) > 0) ++e;
          while (e > lo && !(gvAt(e - 1) > 0)) --e;
          hi = e;
        }
        const double reach = halfWidth / std::fabs(gx) + 1;
        bandLo = std::max(bandLo, int(std::fmax(std::floor(iStar - reach), bandLo - 1.0)));
        bandHi = std::min(bandHi, int(std::fmin(std::ceil(iStar + reach), bandHi + 1.0)));
      } else if (!(row > 0)) {
        hi = lo;
      }
      if (halfWidth > 0)
        for (int i = bandLo; i < bandHi; ++i) {
          const double gv = gvAt(i);
          if (std::fabs(gv) >= halfWidth) continue;
          covered += lobe[size_t(j) * N + i] * (0.5 + 0.5 * gv / halfWidth - (gv > 0 ? 1.0 : 0.0));
        }
    }
    aboveLo[j] = lo;
    aboveHi[j] = hi;
    if (lo < hi) h.aboveTotal += prefix[size_t(j) * (N + 1) + hi] - prefix[size_t(j) * (N + 1) + lo];
  }
  covered += h.aboveTotal;
  h.scale = h.aboveTotal > 0 ? covered / h.aboveTotal : 1.0;
  return h;
}

void ReflectionConeScratch::sumRuns(const float* W, const Cell& c) {
  const SurfaceBuffer& B = buffer;
  const int N = B.resolution();
  for (int j = c.j0; j < c.j1; ++j) {
    const int lo = std::max({c.i0, aboveLo[j], B.coveredBegin(j)});
    const int hi = std::min({c.i1, aboveHi[j], B.coveredEnd(j)});
    // Runs of one item: summed in registers, one entry update per run.
    const uint32_t* ids = B.itemRow(j);
    const float* wRow = W + size_t(j) * N;
    for (int i = lo; i < hi;) {
      const uint32_t id = ids[i];
      int k = i + 1;
      while (k < hi && ids[k] == id) ++k;
      if (id == SurfaceBuffer::kBackground) {
        i = k;
        continue;
      }
      double w = 0, wi = 0;
      for (; i < k; ++i) {
        w += wRow[i];
        wi += double(wRow[i]) * i;
      }
      backgroundWeight -= w;
      const uint32_t obj = itemObject[id];
      if (obj >= kLightItem) {
        lightWeight[obj - kLightItem] += w;
        continue;
      }
      int& e = entryOf[obj];
      if (e < 0) {
        e = int(entries.size());
        entries.push_back({});
        entries.back().object = obj;
        entries.back().cell = c.index;
      }
      Entry& en = entries[e];
      en.w += w;
      en.ci += wi;
      en.cj += w * j;
    }
  }
}

void ReflectionConeScratch::moveOutlineShares(const float* W, const Cell& c) {
  const SurfaceBuffer& B = buffer;
  const int N = B.resolution();
  for (const SurfaceBuffer::Partial& pa : B.partials()) {
    const int i = int(pa.pixel % uint32_t(N)), j = int(pa.pixel / uint32_t(N));
    if (i < c.i0 || i >= c.i1 || j < c.j0 || j >= c.j1 || i < aboveLo[j] || i >= aboveHi[j]) continue;
    const double w = double(W[pa.pixel]) * pa.share;
    lightWeight[itemObject[pa.item] - kLightItem] += w;
    const uint32_t id = B.itemAt(i, j);
    if (id == SurfaceBuffer::kBackground) {
      backgroundWeight -= w;
      continue;
    }
    const uint32_t obj = itemObject[id];
    if (obj >= kLightItem) {
      lightWeight[obj - kLightItem] -= w;
      continue;
    }
    Entry& en = entries[entryOf[obj]];
    en.w -= w;
    en.ci -= w * i;
    en.cj -= w * j;
  }
}

namespace {

/// Whether pixel (i, j) shows the entry's object with lobe weight (the callers keep to the spans above the
/// horizon).
bool showsEntry(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en, const float* W, int i, int j) {
  const uint32_t id = L.buffer.itemAt(i, j);
  return id != SurfaceBuffer::kBackground && L.itemObject[id] == en.object &&
         W[size_t(j) * L.buffer.resolution() + i] > 0;
}

}  // namespace

void ReflectionConeScratch::choosePixels(const float* W, const Cell& c, size_t first) {
  const SurfaceBuffer& B = buffer;
  for (size_t e = first; e < entries.size(); ++e) {
    Entry& en = entries[e];
    entryOf[en.object] = -1;
    en.pi = -1;
    if (!(en.w > 0)) continue;  // only light-outline pixels, all but given to the light: no shade point
    const double fi = en.ci / en.w, fj = en.cj / en.w;
    int bi = std::clamp(int(std::lround(fi)), c.i0, c.i1 - 1), bj = std::clamp(int(std::lround(fj)), c.j0, c.j1 - 1);
    auto shows = [&](int i, int j) { return i >= aboveLo[j] && i < aboveHi[j] && showsEntry(*this, en, W, i, j); };
    if (!shows(bi, bj)) {
      double best = INFINITY;
      bi = -1;
      for (int j = c.j0; j < c.j1; ++j)
        for (int i = std::max(c.i0, B.discBegin(j)); i < std::min(c.i1, B.discEnd(j)); ++i) {
          const double d = (i - fi) * (i - fi) + (j - fj) * (j - fj);
          if (d < best && shows(i, j)) {
            best = d;
            bi = i;
            bj = j;
          }
        }
    }
    en.pi = bi;
    en.pj = bj;
  }
}

namespace {

/// Edges[0..M] (0 .. n, strictly increasing) at the quantiles k / M of the weights m[0..n) raised to `warp`.
void quantileEdges(std::vector<double>& m, int M, double warp, std::vector<int>& edges) {
  const int n = int(m.size());
  double total = 0;
  for (double& v : m) total += v = v > 0 ? std::pow(v, warp) : 0.0;
  edges.assign(M + 1, 0);
  edges[M] = n;
  double below = 0;  // sum of m[i] for i < x
  int x = 0;
  for (int k = 1; k < M; ++k) {
    const double target = total * k / M;
    while (x < n && below + 0.5 * m[x] < target) below += m[x++];
    edges[k] = std::clamp(x, edges[k - 1] + 1, n - (M - k));
  }
}

}  // namespace

void ReflectionConeScratch::placeCells(const float* W, int M, double warp) {
  const int N = buffer.resolution();
  M = std::clamp(M, 1, N);
  if (!(warp > 0) || M < 3) {
    cellX.resize(M + 1);
    for (int k = 0; k <= M; ++k) cellX[k] = k * N / M;
    cellY = cellX;
    return;
  }
  marginal.assign(N, 0.0);
  for (int j = 0; j < N; ++j)
    for (int i = aboveLo[j]; i < aboveHi[j]; ++i) marginal[i] += W[size_t(j) * N + i];
  quantileEdges(marginal, M, warp, cellX);
  marginal.assign(N, 0.0);
  for (int j = 0; j < N; ++j)
    for (int i = aboveLo[j]; i < aboveHi[j]; ++i) marginal[j] += W[size_t(j) * N + i];
  quantileEdges(marginal, M, warp, cellY);
}

ReflectionConeScratch::Cell ReflectionConeScratch::cellAt(uint32_t index) const {
  const int M = int(cellX.size()) - 1;
  const int ci = int(index) % M, cj = int(index) / M;
  return {cellX[ci], cellX[ci + 1], cellY[cj], cellY[cj + 1], index};
}

void ReflectionConeScratch::sumCells(const float* W, int M, double aboveTotal, double warp) {
  entries.clear();
  placeCells(W, M, warp);
  M = int(cellX.size()) - 1;
  // The background takes what the visited pixels do not: the passes visit only covered spans.
  backgroundWeight = aboveTotal;
  for (int cj = 0; cj < M; ++cj)
    for (int ci = 0; ci < M; ++ci) {
      const Cell c = cellAt(uint32_t(cj * M + ci));
      const size_t first = entries.size();
      sumRuns(W, c);
      moveOutlineShares(W, c);
      choosePixels(W, c, first);
    }
}

void ConeReflectionEstimator::mapItems(ReflectionConeScratch& L) const {
  const SurfaceBuffer& B = L.buffer;
  L.itemObject.resize(B.itemCount());
  for (uint32_t id = 0; id < B.itemCount(); ++id) {
    const SurfaceItem& it = B.item(id);
    L.itemObject[id] = it.object;
  }
  L.lightWeight.assign(m_access.scene.lights.size(), 0.0);
}

void ConeReflectionEstimator::makeShadePoints(ReflectionConeScratch& L, float footprint) const {
  const ConeView& view = L.buffer.view();
  const int N = L.buffer.resolution();
  for (ReflectionConeScratch::Entry& en : L.entries) {
    SurfaceHit hit;
    en.valid = en.pi >= 0 && pixelHit(L.buffer, en.pi, en.pj, hit);
    if (!en.valid) continue;
    // Textures are filtered over the entry's cell: the width the cone grows by from its near plane (a secondary
    // cone's start disc, tMin in front of its apex) to the hit, times the cell's share of the buffer's side (the
    // geometric mean of its width and height in pixels over N), plus the width of the surface it starts from, as a
    // ray's footprint grows from its origin's (Ray::widthAt).
    const ReflectionConeScratch::Cell c = L.cellAt(en.cell);
    const double side = std::sqrt(double(c.i1 - c.i0) * (c.j1 - c.j0)) / N;
    const double fromStart = std::max(0.0, view.toLocal(hit.p).z - view.zNear());
    const float cellWidth = footprint + float(2 * view.spread() * fromStart * side);
    en.sp = makeShadingPoint(hit, view.pixelDirectionWorld(en.pi, en.pj), cellWidth);
  }
}

namespace {

/// f(i, j, w) for each pixel of the entry's cell above the horizon that shows its object with lobe weight w, row by
/// row: the pixels forEachEntryPixel visits, in its order.
template <class F>
void forEachEntryPixelIndex(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en, const float* W,
                            const F& f) {
  const int N = L.buffer.resolution();
  const ReflectionConeScratch::Cell c = L.cellAt(en.cell);
  for (int j = c.j0; j < c.j1; ++j)
    for (int i = std::max(c.i0, L.aboveLo[j]); i < std::min(c.i1, L.aboveHi[j]); ++i)
      if (showsEntry(L, en, W, i, j)) f(i, j, double(W[size_t(j) * N + i]));
}

/// The sum of the lobe weights of the pixels forEachEntryPixel visits, in its order.
double entryPixelWeight(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en, const float* W) {
  double weight = 0;
  forEachEntryPixelIndex(L, en, W, [&](int, int, double w) { weight += w; });
  return weight;
}

}  // namespace

template <typename Visit>
void ConeReflectionEstimator::forEachEntryPixel(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en,
                                                const float* W, const Visit& visit) const {
  const SurfaceBuffer& B = L.buffer;
  forEachEntryPixelIndex(L, en, W, [&](int i, int j, double w) {
    SurfaceHit hit;
    if (!pixelHit(B, i, j, hit)) return;
    const Vec3 d = B.view().pixelDirectionWorld(i, j);
    const Vec3 ng = dot(hit.ng, d) > 0 ? -hit.ng : hit.ng, ns = dot(hit.ns, d) > 0 ? -hit.ns : hit.ns;
    visit(w, hit.p, reflect(d, ns), ng);
  });
}

void ConeReflectionEstimator::entryHighlight(const ReflectionConeScratch& L, const ReflectionConeScratch::Entry& en,
                                             const float* W, double* lightMass, HighlightLobe* lightLobe,
                                             GlossyRegion* region) const {
  const size_t nLights = m_access.scene.lights.size();
  const double e = m_access.material(en.sp).specularLobe().exponent;
  double weight = 0;
  std::fill(lightMass, lightMass + nLights, 0.0);
  // The mass-weighted sums of the mirror directions ride in the lobes' axes until they are normalised.
  std::fill(lightLobe, lightLobe + nLights, HighlightLobe{});
  forEachEntryPixel(L, en, W, [&](double w, const Vec3& p, const Vec3& r, const Vec3& ng) {
    weight += w;
    if (region) region->add(w, p, r, ng);
    for (uint32_t k = 0; k < nLights; ++k) {
      const double m = w * m_access.light(k).lobeMass(p, r, ng, e);
      lightMass[k] += m;
      lightLobe[k].axis += r * float(m);
    }
  });
  const Vec3 own = mirrorDirection(en.sp);
  if (weight > 0) {
    for (size_t k = 0; k < nLights; ++k) {
      const double len = length(lightLobe[k].axis);
      // The directions' spread widens the lobe as a secondary cone's (makeSecondaryCone).
      const double rho2 = lightMass[k] > 0 ? squaredSpread(len / lightMass[k]) : 0.0;
      lightLobe[k] = len > 0 ? HighlightLobe{lightLobe[k].axis / float(len), widenedExponent(e, rho2)}
                             : HighlightLobe{own, e};
      lightMass[k] /= weight;
    }
    return;
  }
  // Only outline pixels: the shade point alone.
  if (region) region->add(en.w, en.sp.p, own, en.sp.ng);
  for (uint32_t k = 0; k < nLights; ++k) {
    lightMass[k] = m_access.light(k).lobeMass(en.sp.p, own, en.sp.ng, e);
    lightLobe[k] = {own, e};
  }
}

double ConeReflectionEstimator::regionPathWeight(const Gather& g, double entryScale, double regionWeight,
                                                 uint32_t object) const {
  const MaterialModel& mat = m_access.material(m_access.shape(object).material());
  return g.weight * regionWeight * entryScale * mat.specularReflectance().maxComponent();
}

void ConeReflectionEstimator::collectRegions(const Gather& g, double entryScale, ReflectionConeScratch& L,
                                             int depth) const {
  L.regions.clear();
  L.regionIncoming.clear();
  L.regionObject.clear();
  L.regionSide.clear();
  L.regionFootprint.clear();
  L.regionOfEntry.assign(L.entries.size(), -1);
  const size_t nLights = m_access.scene.lights.size();
  L.entryLightMass.assign(L.entries.size() * nLights, 0.0);
  L.entryLightLobe.assign(L.entries.size() * nLights, HighlightLobe{});
  const bool perCell = m_options.conePerCell && depth == 0;
  const auto glossy = [&](const ReflectionConeScratch::Entry& en) {
    return en.valid && m_access.material(en.sp).specularLobe().isGlossy();
  };
  // A region's weight is known before its pixels are visited: per object the sum of its entries', per cell its
  // pixels' (only outline pixels: the entry's). Regions below minPathWeight get no secondary cone (their shade
  // points' reflections go to rays), so their entries skip the highlight's per-pixel work.
  if (!perCell)
    for (const ReflectionConeScratch::Entry& en : L.entries)
      if (glossy(en)) L.objectWeight[en.object] += en.w;
  for (size_t e = 0; e < L.entries.size(); ++e) {
    const ReflectionConeScratch::Entry& en = L.entries[e];
    if (!glossy(en)) continue;
    const double pixels = perCell ? entryPixelWeight(L, en, g.lobe) : 0.0;
    const double regionWeight = !perCell ? L.objectWeight[en.object] : pixels > 0 ? pixels : en.w;
    if (regionPathWeight(g, entryScale, regionWeight, en.object) < m_options.minPathWeight) continue;
    double* mass = L.entryLightMass.data() + e * nLights;
    HighlightLobe* lobe = L.entryLightLobe.data() + e * nLights;
    if (perCell) {
      L.regionOfEntry[e] = int(L.regions.size());
      entryHighlight(L, en, g.lobe, mass, lobe, &L.regions.emplace_back());
      L.regionObject.push_back(en.object);
      L.regionSide.push_back(windingSide(en.sp));
      L.regionFootprint.push_back(en.sp.footprint);
      continue;
    }
    entryHighlight(L, en, g.lobe, mass, lobe);
    int& r = L.regionOf[en.object];
    if (r < 0) {
      r = int(L.regions.size());
      L.regions.emplace_back();
      L.regionObject.push_back(en.object);
      L.regionSide.push_back(windingSide(en.sp));
      L.regionFootprint.push_back(en.sp.footprint);
    }
    L.regionOfEntry[e] = r;
    L.regions[r].add(en.w, en.sp.p, mirrorDirection(en.sp), en.sp.ng);
  }
  if (!perCell)
    for (const ReflectionConeScratch::Entry& en : L.entries) L.objectWeight[en.object] = 0;
}

void ConeReflectionEstimator::secondaryCones(const Gather& g, double entryScale, ReflectionConeScratch& L,
                                             const Integrator& integrator, const PathContext& path,
                                             ThreadScratch& scratch, Debug* debug) const {
  // §5.1 Glossy surfaces seen: one secondary cone per shading cell and object (from the mirror directions and
  // positions of the entry's pixels), or per object over the whole buffer (from its shade points), evaluated
  // before shading so that its result is the specular term of the entry's (the object's) shade points.
  collectRegions(g, entryScale, L, path.depth);
  const Scene& scene = m_access.scene;
  for (size_t r = 0; r < L.regions.size(); ++r) {
    const uint32_t obj = L.regionObject[r];
    const Shape& shape = m_access.shape(obj);
    const uint32_t material = shape.material();
    const MaterialModel& mat = m_access.material(material);
    // The region's shade points carry this share of the pixel (collectRegions kept it above minPathWeight).
    const double share = g.weight * L.regions[r].weight * entryScale;
    const double weight = regionPathWeight(g, entryScale, L.regions[r].weight, obj);
    const SecondaryCone sc = makeSecondaryCone(L.regions[r], mat.specularLobe().exponent, m_options);
    ReflectionConeScratch& child = level(scratch, path.depth + 1);
    Gather cg;
    cg.weight = weight;
    cg.cone = sc.cone;
    cg.normal = sc.normal;
    cg.cells = cellsFor(path.depth + 1, weight);
    cg.footprint = L.regionFootprint[r];
    if (!shape.seesItself(g.cone.origin)) {
      cg.exclude = obj;
    } else {
      cg.ownObject = obj;
      cg.ownSide = L.regionSide[r];
      cg.cone = shape.fitStartDisc(cg.cone, sc.normal);
    }
    cg.renormalize = true;
    cg.mass = child.lobeLayout.fill(cg.cone.spread, sc.exponent, child.lobe.data());
    rowPrefixSums(child.lobe.data(), child.buffer.resolution(), child.lobePrefix.data());
    cg.lobe = child.lobe.data();
    cg.prefix = child.lobePrefix.data();
    PathContext regionPath = path.child(kBranchRegion + r);
    regionPath.weight = share;
    const Color c = gather(cg, integrator, regionPath, scratch, nullptr);
    L.regionIncoming.push_back(c);
    if (debug)
      debug->secondaries.push_back(fmt::format(
          "object {} (material '{}'): axis ({:.4f}, {:.4f}, {:.4f}), half-angle {:.2f} deg, start disc r0 {:.4g}, "
          "effective exponent {:.3g} (rms mirror spread {:.2f} deg), region weight {:.4f}, path weight {:.6g}, grid "
          "{}x{}, incoming ({:.4f}, {:.4f}, {:.4f})",
          obj, scene.materials[material].name, sc.cone.axis.x, sc.cone.axis.y, sc.cone.axis.z,
          sc.halfAngle * 180 / kPiD, sc.cone.tMin * sc.cone.spread, sc.exponent, sc.rmsSpread * 180 / kPiD,
          L.regions[r].weight, weight, cg.cells, cg.cells, c.r, c.g, c.b));
  }
}

Color ConeReflectionEstimator::shadeEntries(const Gather& g, double entryScale, const ReflectionConeScratch& L,
                                            bool deeper, const Integrator& integrator, const PathContext& path,
                                            ThreadScratch& scratch, Debug* debug) const {
  // Surfaces seen in a reflection use the scene's shadow mode (shadow cones inside reflections).
  Color sum;
  for (size_t e = 0; e < L.entries.size(); ++e) {
    const ReflectionConeScratch::Entry& en = L.entries[e];
    if (!en.valid) continue;
    SpecularPreset presetValue;
    const SpecularPreset* preset = nullptr;
    if (deeper && m_access.material(en.sp).specularLobe().isGlossy() && L.regionOfEntry[e] >= 0) {
      const size_t at = e * m_access.scene.lights.size();
      presetValue = {L.regionIncoming[L.regionOfEntry[e]], L.entryLightMass.data() + at, L.entryLightLobe.data() + at};
      preset = &presetValue;
    }
    PathContext child = path.child((uint64_t(en.cell) << 20) + en.object);
    child.weight = g.weight * en.w * entryScale;
    const Color Lo = integrator.shade(en.sp, child, scratch, nullptr, preset);
    sum += Lo * float(en.w);
    if (debug) {
      ++debug->shadePoints;
      debug->shaded.push_back({en.cell, en.object, Lo});
    }
  }
  return sum;
}

Color ConeReflectionEstimator::gather(const Gather& g, const Integrator& integrator, const PathContext& path,
                                      ThreadScratch& scratch, Debug* debug) const {
  const Scene& scene = m_access.scene;
  ReflectionConeScratch& L = level(scratch, path.depth);
  const int N = L.buffer.resolution();
  ++scratch.counters.cones;
  // §5 Draw everything the cone sees with the depth test: the cone BVH (no early exit), unbounded shapes and lights beside.
  draw(g, L.buffer, scratch);
  // Effective weights: the lobe's, 0 for directions below the reflecting surface (they stay in the mass).
  const ReflectionConeScratch::Horizon h = L.findHorizon(g.lobe, g.prefix, g.normal);
  mapItems(L);
  // §5 Shading cells (an M x M grid): emitters and the background exactly per pixel; each surface once per cell,
  // at its pixel nearest the weighted centroid (midpoint rule), weighted by the sum of its pixels' weights.
  // Weights are summed unscaled; the horizon's scale multiplies the result (every term is linear in them).
  const int M = std::clamp(g.cells, 1, N);
  L.sumCells(g.lobe, M, h.aboveTotal, path.depth == 0 ? m_options.cellWarp : 0.0);
  makeShadePoints(L, g.footprint);
  Color sum = scene.background * float(std::max(0.0, L.backgroundWeight));
  // The lights are drawn (they hide what lies behind them) but their weights are left out: Integrator::shade adds
  // each light's exact highlight (leavesHighlights).
  const bool deeper = path.depth + 1 < m_settings.maxDepth;
  const double entryScale = h.scale / (g.renormalize && g.mass > 0 ? g.mass : 1.0);
  L.regions.clear();
  if (deeper) secondaryCones(g, entryScale, L, integrator, path, scratch, debug);
  sum += shadeEntries(g, entryScale, L, deeper, integrator, path, scratch, debug);
  for (uint32_t obj : L.regionObject) L.regionOf[obj] = -1;
  L.regionObject.clear();
  if (debug) {
    debug->buffer = &L.buffer;
    debug->weights.assign(size_t(N) * N, 0.0f);
    for (int j = 0; j < N; ++j)
      for (int i = L.aboveLo[j]; i < L.aboveHi[j]; ++i)
        debug->weights[size_t(j) * N + i] = float(g.lobe[size_t(j) * N + i] * h.scale);
    debug->cone = g.cone;
    debug->apertureMass = g.mass;
    debug->cells = M;
    debug->cellX = L.cellX;
    debug->cellY = L.cellY;
  }
  sum = sum * float(h.scale);
  return g.renormalize && g.mass > 0 ? sum / float(g.mass) : sum;
}

bool ConeReflectionEstimator::gathers(const ShadingPoint& sp, const PathContext& path) const {
  const MaterialModel& mat = m_access.material(sp);
  if (!mat.specularLobe().isGlossy() || !m_access.cones) return false;
  return path.primary() || path.weight * mat.specularReflectance().maxComponent() >= m_options.minPathWeight;
}

Color ConeReflectionEstimator::incomingImpl(const ShadingPoint& sp, const Integrator& integrator,
                                            const PathContext& path, ThreadScratch& scratch, Debug* debug) const {
  const MaterialModel& material = m_access.material(sp);
  const SpecularLobe lobe = material.specularLobe();
  const double ks = material.specularReflectance().maxComponent();
  if (!lobe.isGlossy() || !m_access.cones) return mirrorIncoming(sp, integrator, path, scratch, ks);
  if (!gathers(sp, path)) return m_rays.incoming(sp, integrator, path, scratch);
  const Table& t = m_tables[sp.hit.material];
  const double e = lobe.exponent;
  const Vec3 r = mirrorDirection(sp);
  const bool first = path.primary();
  const double weight = path.weight * ks;

  Gather g;
  g.weight = weight;
  g.cone.origin = sp.spawn;
  g.cone.axis = r;
  g.cone.spread = static_cast<float>(t.spread);
  g.cone.tMin = 0.25f * spawnOffset(sp.p);  // the receiver's own surface (an offset away) stays in front
  g.cone.tMax = INFINITY;
  g.lobe = t.lobe[depthClass(path.depth)].data();
  g.prefix = t.prefix[depthClass(path.depth)].data();
  g.mass = t.mass;
  g.normal = sp.ng;
  g.cells = cellsFor(path.depth, weight);
  g.footprint = sp.footprint;
  // Tail rays only where the cap truncated the aperture (low exponents: a real share of the lobe is outside);
  // elsewhere the missing 1 - lobeMass is renormalised away (see the header).
  const bool capped = 1 - t.mass > 1.5 * (1 - m_options.lobeMass);
  const bool tail = first && m_options.tailRays > 0 && capped;
  g.renormalize = !tail;
  const Color inside = gather(g, integrator, path, scratch, debug);

  // The lobe outside the aperture, unbiased: stratified directions from the lobe restricted to angles > a,
  // cos = cos(a) u^(1/(e+1)) (the lobe's cos^(e+1) CDF scaled to [0, cos^(e+1) a]), each carrying (1 - mass)/K.
  Color outside;
  if (tail) {
    const int K = m_options.tailRays;
    Vec2 u[16];
    const int k = std::min(K, 16);
    stratifiedPoints2D(k, path.sampler->streamSeed(SampleDim::Lobe, path.key, 1), u);
    const double cosA = 1.0 / std::sqrt(1 + t.spread * t.spread);
    const Frame lobe = Frame::fromZ(r);
    const int64_t rays = k * path.lobePaths;  // the rays sampling the tail side by side, as glossy rays count them
    const float tailSpread = lobeRaySpread(float(e), rays);
    for (int s = 0; s < k; ++s) {
      const double c = cosA * std::pow(std::max(double(u[s].x), 1e-12), 1.0 / (e + 1));
      const double sn = std::sqrt(std::max(0.0, 1 - c * c));
      const double phi = 2 * kPiD * u[s].y;
      const Vec3 w = lobe.toWorld({float(sn * std::cos(phi)), float(sn * std::sin(phi)), float(c)});
      if (dot(w, sp.ng) <= 0) continue;
      ++scratch.counters.reflectionRays;
      // A light hit brings nothing: the caller's exact highlight holds the light over the whole lobe.
      SurfaceHit hit;
      // As a glossy ray's footprint: the pixel's, growing with the ray's share of the lobe (lobeRaySpread).
      const Ray ray{sp.spawn, w, 0.0f, INFINITY, sp.footprint, tailSpread};
      const bool found = m_access.rays.intersect(ray, hit);
      if (found && hit.light) continue;
      // Each tail ray carries (1 - mass) / k of the lobe, times the surface's specular reflectance.
      outside += integrator.radianceOfHit(w, found ? &hit : nullptr,
                                          path.lobeRayChild(kBranchTail + s, ks * (1 - t.mass) / k, rays), scratch,
                                          nullptr, found ? ray.widthAt(hit.t) : 0);
    }
    outside = outside * float((1 - t.mass) / k);
  }
  if (debug) {
    debug->inAperture = inside;
    debug->tail = outside;
  }
  return inside + outside;
}

Color ConeReflectionEstimator::incoming(const ShadingPoint& sp, const Integrator& integrator, const PathContext& path,
                                        ThreadScratch& scratch) const {
  return incomingImpl(sp, integrator, path, scratch, nullptr);
}

uint32_t ConeReflectionEstimator::Debug::cellOf(int i, int j) const {
  const auto column = std::upper_bound(cellX.begin(), cellX.end(), i) - cellX.begin() - 1;
  const auto row = std::upper_bound(cellY.begin(), cellY.end(), j) - cellY.begin() - 1;
  return uint32_t(row * cells + column);
}

Color ConeReflectionEstimator::incomingDebug(const ShadingPoint& sp, const Integrator& integrator,
                                             const PathContext& path, ThreadScratch& scratch, Debug& debug) const {
  return incomingImpl(sp, integrator, path, scratch, &debug);
}

}  // namespace ct
