#include "cone/cone_buffer.h"

#include <bit>

namespace ct {
namespace {

constexpr double kBinomial[6][6] = {{1, 0, 0, 0, 0, 0},  {1, 1, 0, 0, 0, 0},  {1, 2, 1, 0, 0, 0},
                                    {1, 3, 3, 1, 0, 0},  {1, 4, 6, 4, 1, 0},  {1, 5, 10, 10, 5, 1}};

/// Solid-angle weight up to the constant (2h/N)^2, as a function of u' = 4 (X^2 + Y^2) in [0, 1].
inline double weightOf(double h2, double u) {
  const double a = 1 + h2 * u;
  return 1.0 / (a * std::sqrt(a));
}

/// Real solution set of A x^2 + B x + C >= 0 as up to two closed intervals; returns their count.
int quadraticNonNegative(double A, double B, double C, double lo[2], double hi[2]) {
  if (A == 0) {
    if (B > 0) { lo[0] = -C / B; hi[0] = INFINITY; return 1; }
    if (B < 0) { lo[0] = -INFINITY; hi[0] = -C / B; return 1; }
    if (C >= 0) { lo[0] = -INFINITY; hi[0] = INFINITY; return 1; }
    return 0;
  }
  const double D = B * B - 4 * A * C;
  if (D < 0) {
    if (A > 0) { lo[0] = -INFINITY; hi[0] = INFINITY; return 1; }
    return 0;
  }
  // Numerically stable roots.
  const double q = -0.5 * (B + std::copysign(std::sqrt(D), B));
  double r1 = q != 0 ? q / A : 0.0, r2 = q != 0 ? C / q : 0.0;
  if (r1 > r2) std::swap(r1, r2);
  if (A < 0) { lo[0] = r1; hi[0] = r2; return 1; }
  lo[0] = -INFINITY; hi[0] = r1;
  lo[1] = r2; hi[1] = INFINITY;
  return 2;
}

/// The far plane f . q <= c against a sphere (local centre m, k = |m|^2 - r^2) along the directions
/// w = (s X, s Y, 1) of one row, as quadratics in X. w crosses the plane at depth zF = c / (f.w) (f.w > 0 for the
/// directions that reach the light); F = (f.w)^2 (|zF w - m|^2 - r^2) <= 0 iff that crossing lies inside (or on) the
/// sphere, G = (f.w) (zF (w.w) - w.m) >= 0 iff the middle of the ray's chord through the sphere lies before it.
struct FarRow {
  double F[3], G[3];  ///< coefficients of X^2, X, 1
  FarRow(const Vec3d& m, double k, double s, double Y, const Vec3d& f, double c) {
    const double al = s * m.x, be = s * Y * m.y + m.z;  // w.m = al X + be
    const double ga = s * f.x, de = s * Y * f.y + f.z;  // f.w = ga X + de
    const double c1 = s * s * Y * Y + 1;                // w.w = s^2 X^2 + c1
    F[0] = c * c * s * s - 2 * c * al * ga + k * ga * ga;
    F[1] = -2 * c * (al * de + be * ga) + 2 * k * ga * de;
    F[2] = c * c * c1 - 2 * c * be * de + k * de * de;
    G[0] = c * s * s - al * ga;
    G[1] = -(al * de + be * ga);
    G[2] = c * c1 - be * de;
  }
};

}  // namespace

ConeBuffer::ConeBuffer(int resolution) {
  m_n = std::clamp(resolution, kMinResolution, kMaxResolution);
  m_words = (m_n + 63) / 64;
  const size_t cells = size_t(m_n) * m_words;
  m_bits.assign(cells, 0);
  m_discBits.assign(cells, 0);
  m_discLo.assign(m_n, 0);
  m_discHi.assign(m_n, 0);
  m_rowFull.assign(m_n, 0);
  m_winding.resize(m_n);
  Cone unit;  // any valid cone: the tables below depend on N only
  unit.spread = 1;
  m_view.set(unit, m_n);

  layOutDisc();
  buildWeightTables();
  invertChebyshevVandermonde();
  reset(unit);
}

void ConeBuffer::layOutDisc() {
  // Light pixels: centre inside the disc of radius 0.5; each row's are one contiguous span.
  m_lightPixels = 0;
  for (int j = 0; j < m_n; ++j) {
    int lo = m_n, hi = 0;
    for (int i = 0; i < m_n; ++i) {
      if (!m_view.inDisc(i, j)) continue;
      lo = std::min(lo, i);
      hi = i + 1;
      m_discBits[size_t(j) * m_words + (i >> 6)] |= uint64_t(1) << (i & 63);
    }
    m_discLo[j] = lo < hi ? lo : 0;
    m_discHi[j] = lo < hi ? hi : 0;
    m_lightPixels += std::max(0, hi - lo);
  }
}

void ConeBuffer::buildWeightTables() {
  // Weight tables (see blockedFraction): prefix sums of X'^(2m) over columns, Y'^2 per row, disc moments.
  m_prefix.assign(size_t(m_n + 1) * kTerms, 0.0);
  for (int i = 0; i < m_n; ++i) {
    const double x2 = 4 * m_view.pixelCenter(i) * m_view.pixelCenter(i);
    double p = 1;
    for (int m = 0; m < kTerms; ++m, p *= x2) m_prefix[size_t(i + 1) * kTerms + m] = m_prefix[size_t(i) * kTerms + m] + p;
  }
  // The odd moments X'^(2m+1), for the cosine-weighted share (visibleCosineFraction).
  m_prefixOdd.assign(size_t(m_n + 1) * kTerms, 0.0);
  for (int i = 0; i < m_n; ++i) {
    const double x = 2 * m_view.pixelCenter(i), x2 = x * x;
    double p = x;
    for (int m = 0; m < kTerms; ++m, p *= x2)
      m_prefixOdd[size_t(i + 1) * kTerms + m] = m_prefixOdd[size_t(i) * kTerms + m] + p;
  }
  m_rowY2.resize(m_n);
  for (int j = 0; j < m_n; ++j) m_rowY2[j] = 4 * m_view.pixelCenter(j) * m_view.pixelCenter(j);
  m_discMoments.fill(0);
  for (int j = 0; j < m_n; ++j)
    for (int i = m_discLo[j]; i < m_discHi[j]; ++i) {
      const double u = 4 * m_view.pixelCenter(i) * m_view.pixelCenter(i) + m_rowY2[j];
      double p = 1;
      for (int k = 0; k < kTerms; ++k, p *= u) m_discMoments[k] += p;
    }

  // S_k of each wholly covered row: the same per-row expansion blockedFraction applies to runs, over the disc span.
  // The same for the odd moments X' u'^k, for visibleCosineFraction's rows the horizon leaves whole.
  m_rowMoments.assign(size_t(m_n) * kTerms, 0.0);
  m_rowMomentsOdd.assign(size_t(m_n) * kTerms, 0.0);
  for (int j = 0; j < m_n; ++j) {
    std::array<double, kTerms> q{}, qo{}, S{}, So{};
    const size_t k0 = size_t(m_discLo[j]) * kTerms, k1 = size_t(m_discHi[j]) * kTerms;
    for (int m = 0; m < kTerms; ++m) {
      q[m] += m_prefix[k1 + m] - m_prefix[k0 + m];
      qo[m] += m_prefixOdd[k1 + m] - m_prefixOdd[k0 + m];
    }
    addRowMoments(j, q, S);
    addRowMoments(j, qo, So);
    for (int k = 0; k < kTerms; ++k) {
      m_rowMoments[size_t(j) * kTerms + k] = S[k];
      m_rowMomentsOdd[size_t(j) * kTerms + k] = So[k];
    }
  }
}

void ConeBuffer::invertChebyshevVandermonde() {
  // Chebyshev nodes on [0, 1] and the inverse of their Vandermonde matrix (Gauss–Jordan, once).
  std::array<double, kTerms * 2 * kTerms> aug{};
  for (int l = 0; l < kTerms; ++l) {
    m_nodes[l] = 0.5 * (1 + std::cos(kPiD * (l + 0.5) / kTerms));
    double p = 1;
    for (int k = 0; k < kTerms; ++k, p *= m_nodes[l]) aug[l * 2 * kTerms + k] = p;
    aug[l * 2 * kTerms + kTerms + l] = 1;
  }
  for (int col = 0; col < kTerms; ++col) {
    int piv = col;
    for (int r = col + 1; r < kTerms; ++r)
      if (std::fabs(aug[r * 2 * kTerms + col]) > std::fabs(aug[piv * 2 * kTerms + col])) piv = r;
    for (int k = 0; k < 2 * kTerms; ++k) std::swap(aug[col * 2 * kTerms + k], aug[piv * 2 * kTerms + k]);
    const double inv = 1.0 / aug[col * 2 * kTerms + col];
    for (int k = 0; k < 2 * kTerms; ++k) aug[col * 2 * kTerms + k] *= inv;
    for (int r = 0; r < kTerms; ++r) {
      if (r == col) continue;
      const double f = aug[r * 2 * kTerms + col];
      for (int k = 0; k < 2 * kTerms; ++k) aug[r * 2 * kTerms + k] -= f * aug[col * 2 * kTerms + k];
    }
  }
  for (int k = 0; k < kTerms; ++k)
    for (int l = 0; l < kTerms; ++l) m_vinv[k * kTerms + l] = aug[k * 2 * kTerms + kTerms + l];
}

void ConeBuffer::reset(const Cone& cone) {
  m_view.set(cone, m_n);
  m_clip.set(m_view, 0.5 + kGuardPixels / m_n);
  m_pixelScale = 0.5 * m_n / m_view.spread();
  std::fill(m_bits.begin(), m_bits.end(), 0);
  std::fill(m_rowFull.begin(), m_rowFull.end(), 0);
  m_fullRows = 0;
  m_any = false;
  m_coefValid = false;
  m_winding.clear();
}

bool ConeBuffer::addEdge(const Vec3& a, const Vec3& b, int multiplicity, bool leftward, bool viaTop) {
  if (multiplicity == 0 || !isFinite(a) || !isFinite(b)) return false;
  Vec3d p[2] = {m_view.toLocal(a), m_view.toLocal(b)};
  const uint32_t o[2] = {m_clip.outcode(p[0]), m_clip.outcode(p[1])};
  using CV = ConeClipVolume;
  if ((o[0] | o[1]) & (CV::kNear | CV::kFar)) return false;  // outside the precondition
  // Parts beyond the counted side's guard plane cross rows on the counted side of every pixel centre. The outline
  // they belong to is closed, so only where it crosses that guard matters: each mesh vertex beyond it may be moved
  // to any height of its own. It goes to a fixed height on the escape plane's side of the buffer (the top or bottom
  // guard plane) when it lies beyond that plane, else to one on the other side. Only the parts crossing the counted
  // side's guard or, beyond it, the escape plane then cross rows.
  const uint32_t counted = leftward ? CV::kLeft : CV::kRight, escape = viaTop ? CV::kTop : CV::kBottom;
  const int64_t heights[2] = {viaTop ? belowGuardHeight() : aboveGuardHeight(),
                              viaTop ? aboveGuardHeight() : belowGuardHeight()};
  const auto moved = [&](int k) { return heights[(o[k] & escape) ? 1 : 0]; };
  const uint32_t both = o[0] & o[1];
  if (both & (CV::kLeft | CV::kRight | CV::kTop | CV::kBottom) & ~counted) return false;  // crosses no row
  if (both & counted) {
    if (!((o[0] ^ o[1]) & escape)) return false;
    m_winding.addBeyondGuard(moved(0), moved(1), multiplicity, leftward);
    return true;
  }
  // The side planes in the triangle clipper's order (bits 2..5), each cutting from the inside endpoint. The end
  // beyond the counted plane is always a mesh vertex: that plane is cut first, or after the other side plane, whose
  // cut points lie inside it.
  const uint32_t mask = o[0] | o[1];
  for (int i = 2; i < CV::kPlanes; ++i) {
    if (!(mask & (1u << i))) continue;
    const ClipPlane& plane = m_clip.plane(i);
    const double d0 = plane.eval(p[0]), d1 = plane.eval(p[1]);
    if (d0 >= 0 && d1 >= 0) continue;
    if (d0 < 0 && d1 < 0) return true;  // the rest lies beyond the top or bottom plane, after an earlier cut
    const int out = d0 < 0 ? 0 : 1;
    const Vec3d c = clipPoint(p[1 - out], p[out], out ? d0 : d1, out ? d1 : d0);
    if ((1u << i) == counted) {  // the cut-off part: from the crossing to the moved vertex
      if (out) m_winding.addBeyondGuard(clampedHeight(c), moved(1), multiplicity, leftward);
      else m_winding.addBeyondGuard(moved(0), clampedHeight(c), multiplicity, leftward);
    }
    p[out] = c;
  }
  m_winding.addSegment(project(p[0]), project(p[1]), multiplicity, leftward);
  return true;
}

bool ConeBuffer::fillEdges() {
  bool changed = false;
  m_winding.forEachCoveredRun([&](int j, int i0, int i1) { changed |= orSpan(j, i0, i1); });
  m_winding.clear();
  return changed;
}

bool ConeBuffer::orSpan(int j, int i0, int i1) {
  i0 = std::max(i0, m_discLo[j]);
  i1 = std::min(i1, m_discHi[j]);
  if (i0 >= i1 || m_rowFull[j]) return false;
  if (m_words == 1) {  // N <= 64: one mask, one word
    const uint64_t mask = (~uint64_t(0) >> (64 - (i1 - i0))) << i0;
    uint64_t& row = m_bits[j];
    if ((row | mask) == row) return false;
    row |= mask;
    m_any = true;
    if (row == m_discBits[j]) {
      m_rowFull[j] = 1;
      ++m_fullRows;
    }
    return true;
  }
  uint64_t* row = &m_bits[size_t(j) * m_words];
  const uint64_t* disc = &m_discBits[size_t(j) * m_words];
  bool changed = false;
  for (int w = i0 >> 6, wEnd = (i1 - 1) >> 6; w <= wEnd; ++w) {
    const int a = std::max(i0 - w * 64, 0), b = std::min(i1 - w * 64, 64);
    const uint64_t mask = (b - a == 64 ? ~uint64_t(0) : ((uint64_t(1) << (b - a)) - 1)) << a;
    changed |= (row[w] | mask) != row[w];
    row[w] |= mask;
  }
  if (!changed) return false;
  m_any = true;
  bool full = true;
  for (int w = 0; w < m_words; ++w) full &= row[w] == disc[w];
  if (full) {
    m_rowFull[j] = 1;
    ++m_fullRows;
  }
  return true;
}

bool ConeBuffer::rowNeeds(int j, int i0, int i1) const {
  if (m_rowFull[j]) return false;
  i0 = std::max(i0, m_discLo[j]);
  i1 = std::min(i1, m_discHi[j]);
  if (i0 >= i1) return false;
  const uint64_t* row = &m_bits[size_t(j) * m_words];
  for (int w = i0 >> 6, wEnd = (i1 - 1) >> 6; w <= wEnd; ++w) {
    const int a = std::max(i0 - w * 64, 0), b = std::min(i1 - w * 64, 64);
    const uint64_t mask = (~uint64_t(0) >> (64 - (b - a))) << a;
    if (mask & ~row[w]) return true;  // [i0, i1) lies within the disc span: every masked bit is a light pixel
  }
  return false;
}

bool ConeBuffer::drawFixedTriangle(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) {
  // Exact pre-tests on the bounding box of pixel centres: a covered centre lies in the vertices' closed box, so
  // a box holding no centre, or only centres outside the light or already covered, cannot change anything.
  const int64_t xmin = std::min({a.x, b.x, c.x}) - kSubpixelHalf, xmax = std::max({a.x, b.x, c.x}) - kSubpixelHalf;
  const int64_t ymin = std::min({a.y, b.y, c.y}) - kSubpixelHalf, ymax = std::max({a.y, b.y, c.y}) - kSubpixelHalf;
  const int i0 = static_cast<int>(std::clamp<int64_t>(-((-xmin) >> kSubpixelBits), 0, m_n));  // ceil
  const int i1 = static_cast<int>(std::clamp<int64_t>((xmax >> kSubpixelBits) + 1, 0, m_n));  // floor + 1
  int j0 = static_cast<int>(std::clamp<int64_t>(-((-ymin) >> kSubpixelBits), 0, m_n));
  int j1 = static_cast<int>(std::clamp<int64_t>((ymax >> kSubpixelBits) + 1, 0, m_n));
  if (i0 >= i1) return false;
  while (j0 < j1 && !rowNeeds(j0, i0, i1)) ++j0;
  while (j1 > j0 && !rowNeeds(j1 - 1, i0, i1)) --j1;
  if (j0 >= j1) return false;

  TriangleSpans tri;
  if (!tri.setup(a, b, c, m_n, m_n)) return false;
  bool changed = false;
  tri.forEachSpan(j0, j1, [&](int j, int s0, int s1) { changed |= orSpan(j, s0, s1); });
  return changed;
}

bool ConeBuffer::drawFixedTriangleReference(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) {
  TriangleSpans tri;
  if (!tri.setup(a, b, c, m_n, m_n)) return false;
  bool changed = false;
  for (int j = tri.rowBegin(); j < tri.rowEnd(); ++j) {
    if (m_rowFull[j]) continue;
    int i0, i1;
    tri.span(j, i0, i1);
    changed |= orSpan(j, i0, i1);
  }
  return changed;
}

bool ConeBuffer::drawTriangle(const Vec3& a, const Vec3& b, const Vec3& c) { return drawTriangleImpl(a, b, c, false); }

bool ConeBuffer::drawTriangleReference(const Vec3& a, const Vec3& b, const Vec3& c) {
  return drawTriangleImpl(a, b, c, true);
}

bool ConeBuffer::drawTriangleImpl(const Vec3& a, const Vec3& b, const Vec3& c, bool reference) {
  if (isFull() || !isFinite(a) || !isFinite(b) || !isFinite(c)) return false;
  const Vec3d q0 = m_view.toLocal(a), q1 = m_view.toLocal(b), q2 = m_view.toLocal(c);
  // §4 Trivial reject / accept by outcodes, else clip in 3D before projecting (Figure 11).
  const uint32_t c0 = m_clip.outcode(q0), c1 = m_clip.outcode(q1), c2 = m_clip.outcode(q2);
  if (c0 & c1 & c2) return false;

  // Project to pixel units and snap: u = (X + 0.5) N with X = x / (2 h z).
  const auto drawFixed = [&](const FixedPoint& u, const FixedPoint& v, const FixedPoint& w) {
    return reference ? drawFixedTriangleReference(u, v, w) : drawFixedTriangle(u, v, w);
  };
  if ((c0 | c1 | c2) == 0) return drawFixed(project(q0), project(q1), project(q2));  // wholly inside: no clipping

  ClipPolygon poly;
  poly.v[0] = q0;
  poly.v[1] = q1;
  poly.v[2] = q2;
  poly.count = 3;
  if (m_clip.clip(poly, c0 | c1 | c2) < 3) return false;
  FixedPoint fp[ClipPolygon::kMaxVertices];
  for (int k = 0; k < poly.count; ++k) fp[k] = project(poly.v[k]);
  // A clipped polygon is drawn as a fan; fan edges are shared inside it, so the top-left rule keeps it
  // watertight too.
  bool changed = false;
  for (int k = 1; k + 1 < poly.count; ++k) changed |= drawFixed(fp[0], fp[k], fp[k + 1]);
  return changed;
}

bool ConeBuffer::drawSphere(const Vec3& center, float radius) {
  if (isFull() || !isFinite(center) || !(radius > 0) || !std::isfinite(radius)) return false;
  const Vec3d m = m_view.toLocal(center);
  const double r = radius;
  if (m.z + r < m_view.zNear() || m.z - r > m_view.zFar()) return false;
  if (m_view.hasObliqueFar() && dot(m_view.farNormal(), m) - r > m_view.farOffset()) return false;
  const double k = dot(m, m) - r * r;
  if (k <= 0) return drawEnclosingSphere(m, r);
  // A sphere reaching beyond the far plane covers a direction only where its entry lies before the plane.
  const double fc = m_view.farOffset();
  const bool straddles = std::isfinite(fc) && dot(m_view.farNormal(), m) + r > fc;

  const double s = 2 * m_view.spread();
  int j0 = 0, j1 = m_n;
  if (m.z > r) {
    // Rows whose plane through the apex (containing the local x axis) meets the sphere:
    // (m.z^2 - r^2) s^2 Y^2 - 2 s m.y m.z Y + m.y^2 - r^2 <= 0.
    const double A = (m.z * m.z - r * r) * s * s, B = -2 * s * m.y * m.z, C = m.y * m.y - r * r;
    const double D = B * B - 4 * A * C;
    if (D < 0) return false;
    const double sq = std::sqrt(D);
    spanOfInterval((-B - sq) / (2 * A), (-B + sq) / (2 * A), m_n, j0, j1);
  }

  // Specialised on the far-plane cut so the common case (the whole sphere before the plane) stays a tight loop.
  return straddles ? drawSphereRows<true>(m, k, j0, j1) : drawSphereRows<false>(m, k, j0, j1);
}

template <bool kCutAtFar>
bool ConeBuffer::drawSphereRows(const Vec3d& m, double k, int j0, int j1) {
  // §4 Per row, direction w = (s X, s Y, 1) hits the sphere iff (w.m)^2 - k (w.w) >= 0 and w.m > 0:
  // a quadratic in X (the true conic outline) and a linear condition choosing the front nappe.
  const double s = 2 * m_view.spread();
  bool changed = false;
  const double alpha = s * m.x;
  const double A = alpha * alpha - k * s * s;
  for (int j = j0; j < j1; ++j) {
    if (m_rowFull[j]) continue;
    const double Y = m_view.pixelCenter(j);
    const double beta = s * Y * m.y + m.z;
    const double gamma = s * s * Y * Y + 1;
    double lo[2], hi[2];
    const int count = quadraticNonNegative(A, 2 * alpha * beta, beta * beta - k * gamma, lo, hi);
    double llo = -INFINITY, lhi = INFINITY;  // alpha X + beta > 0
    if (alpha > 0) llo = -beta / alpha;
    else if (alpha < 0) lhi = -beta / alpha;
    else if (!(beta > 0)) continue;
    // The front nappe's interval, cut by the far plane's intervals (hit and (G >= 0 or F <= 0)).
    double clo[4] = {llo}, chi[4] = {lhi};
    int clipCount = 1;
    if constexpr (kCutAtFar) {
      const FarRow row(m, k, s, Y, m_view.farNormal(), m_view.farOffset());
      clipCount = quadraticNonNegative(row.G[0], row.G[1], row.G[2], clo, chi);
      clipCount += quadraticNonNegative(-row.F[0], -row.F[1], -row.F[2], clo + clipCount, chi + clipCount);
      for (int e = 0; e < clipCount; ++e) {
        clo[e] = std::max(clo[e], llo);
        chi[e] = std::min(chi[e], lhi);
      }
    }
    for (int c = 0; c < count; ++c)
      for (int e = 0; e < clipCount; ++e) {
        int i0, i1;
        spanOfInterval(std::max(lo[c], clo[e]), std::min(hi[c], chi[e]), m_n, i0, i1);
        changed |= orSpan(j, i0, i1);
      }
  }
  return changed;
}

bool ConeBuffer::drawPlane(const Vec3& point, const Vec3& unitNormal) {
  if (isFull() || !isFinite(point) || !isFinite(unitNormal)) return false;
  const Vec3d p = m_view.toLocal(point);
  Vec3d n = m_view.dirToLocal(unitNormal);
  double s = -dot(n, p);  // signed distance of the apex from the plane (times |n|)
  if (!(std::fabs(s) > 0)) return false;  // through the apex: a line, no area
  if (s < 0) {
    n = {-n.x, -n.y, -n.z};
    s = -s;
  }
  // §4 A direction w = (2hX, 2hY, 1) meets the plane at depth lambda = s / L, L = -n.w, so
  // zNear <= lambda <= zFar is the strip s / zFar <= L <= s / zNear, linear in (X, Y).
  const double lo = std::isfinite(m_view.zFar()) ? s / m_view.zFar() : 0.0;
  const double hi = s / m_view.zNear();
  if (!(lo <= hi)) return false;
  const double twoH = 2 * m_view.spread();
  const double a = -twoH * n.x;
  // An oblique far plane f . q <= c (a planar light's): the hit lambda w lies before it iff s (f.w) <= c L, i.e.
  // g(X) = ga X + gb <= 0 per row, linear too.
  const Vec3d& f = m_view.farNormal();
  const double fc = m_view.farOffset();
  const bool oblique = m_view.hasObliqueFar();
  const double ga = twoH * (s * f.x + fc * n.x);
  bool changed = false;
  for (int j = 0; j < m_n; ++j) {
    if (m_rowFull[j]) continue;
    const double b = -(twoH * n.y * m_view.pixelCenter(j) + n.z);
    double xlo, xhi;
    if (a > 0) {
      xlo = (lo - b) / a;
      xhi = (hi - b) / a;
    } else if (a < 0) {
      xlo = (hi - b) / a;
      xhi = (lo - b) / a;
    } else {
      if (!(b >= lo && b <= hi)) continue;
      xlo = -INFINITY;
      xhi = INFINITY;
    }
    if (oblique) {
      const double gb = twoH * m_view.pixelCenter(j) * (s * f.y + fc * n.y) + s * f.z + fc * n.z;
      if (ga > 0) xhi = std::min(xhi, -gb / ga);
      else if (ga < 0) xlo = std::max(xlo, -gb / ga);
      else if (gb > 0) continue;
    }
    int i0, i1;
    spanOfInterval(xlo, xhi, m_n, i0, i1);
    changed |= orSpan(j, i0, i1);
  }
  return changed;
}

bool ConeBuffer::drawEnclosingSphere(const Vec3d& m, double r) {
  // From inside, direction w = (s X, s Y, 1) leaves the sphere once, at the depth where |z w - m| = r. That exit
  // lies in [zNear, far plane] iff the point at depth zNear is inside (or on) the sphere and the point where w
  // crosses the far plane outside (or on) it (FarRow): a sphere round both the receiver and the light (a sky dome) blocks nothing of it.
  // |z w - m|^2 - r^2 = A X^2 + B X + C per row, with A = z^2 s^2, B = -2 z s m.x.
  const double s = 2 * m_view.spread(), k = dot(m, m) - r * r;
  const double zn = m_view.zNear(), fc = m_view.farOffset();
  const bool farBound = std::isfinite(fc);
  bool changed = false;
  for (int j = 0; j < m_n; ++j) {
    if (m_rowFull[j]) continue;
    const double Y = m_view.pixelCenter(j);
    const auto coeffs = [&](double z, double& A, double& B, double& C) {
      A = z * z * s * s;
      B = -2 * z * s * m.x;
      C = z * z * (s * s * Y * Y + 1) - 2 * z * (s * Y * m.y + m.z) + k;
    };
    double A, B, C, nlo[2], nhi[2], flo[2] = {-INFINITY}, fhi[2] = {INFINITY};
    coeffs(zn, A, B, C);
    const int nearCount = quadraticNonNegative(-A, -B, -C, nlo, nhi);  // near point inside or on
    int farCount = 1;
    if (farBound) {
      const FarRow row(m, k, s, Y, m_view.farNormal(), fc);
      farCount = quadraticNonNegative(row.F[0], row.F[1], row.F[2], flo, fhi);  // far point outside or on
    }
    for (int a = 0; a < nearCount; ++a)
      for (int b = 0; b < farCount; ++b) {
        int i0, i1;
        spanOfInterval(std::max(nlo[a], flo[b]), std::min(nhi[a], fhi[b]), m_n, i0, i1);
        changed |= orSpan(j, i0, i1);
      }
  }
  return changed;
}

int ConeBuffer::coveredPixels() const {
  int count = 0;
  for (uint64_t w : m_bits) count += std::popcount(w);
  return count;
}

const std::array<double, ConeBuffer::kTerms>& ConeBuffer::weightCoefficients() const {
  if (!m_coefValid) {
    const double h = m_view.spread();
    std::array<double, kTerms> fv;
    for (int l = 0; l < kTerms; ++l) fv[l] = weightOf(h * h, m_nodes[l]);
    m_coef.fill(0);
    for (int k = 0; k < kTerms; ++k)
      for (int l = 0; l < kTerms; ++l) m_coef[k] += m_vinv[k * kTerms + l] * fv[l];
    m_coefValid = true;
  }
  return m_coef;
}

/// Calls f(i0, i1) for every run [i0, i1) of set bits of a coverage row of `words` 64-bit words (runs do not
/// continue across words: a run that crosses a word boundary arrives in two pieces).
template <class F>
[[gnu::always_inline]] inline void forEachRun(const uint64_t* row, int words, F&& f) {
  for (int w = 0; w < words; ++w) {
    uint64_t x = row[w];
    while (x) {
      const int lo = std::countr_zero(x);
      const uint64_t y = ~(x >> lo);
      const int len = y == 0 ? 64 - lo : std::countr_zero(y);
      f(w * 64 + lo, w * 64 + lo + len);
      x = lo + len >= 64 ? 0 : x & (~uint64_t(0) << (lo + len));
    }
  }
}

/// S[k] += sum_m binom(k, m) Y'^(2(k - m)) q[m]: one row's S_k from its column sums q[m] of X'^(2m).
[[gnu::always_inline]] inline void expandRow(double y2, const std::array<double, 6>& q, std::array<double, 6>& S) {
  std::array<double, 6> yp;
  yp[0] = 1;
  for (int k = 1; k < 6; ++k) yp[k] = yp[k - 1] * y2;
  for (int k = 0; k < 6; ++k) {
    double acc = 0;
    for (int m = 0; m <= k; ++m) acc += kBinomial[k][m] * yp[k - m] * q[m];
    S[k] += acc;
  }
}

void ConeBuffer::addRowMoments(int j, const std::array<double, kTerms>& q, std::array<double, kTerms>& S) const {
  expandRow(m_rowY2[j], q, S);
}

// The run sums and the row expansion stay scalar: GCC's pairwise vectorisation of the 6-term arrays stalls on
// store forwarding (measured 25% slower).
__attribute__((optimize("no-tree-vectorize"))) double ConeBuffer::blockedFraction() const {
  if (!m_any) return 0.0;
  if (isFull()) return 1.0;
  const double h = m_view.spread();
  if (!(h <= kPolynomialMaxSpread)) return blockedFractionExact();

  // §4 Solid-angle weights. With X' = 2X, Y' = 2Y and u' = X'^2 + Y'^2 in [0, 1], a light pixel's solid
  // angle is (2h/N)^2 f(u'), f(u') = (1 + h^2 u')^(-3/2). Per cone, f is interpolated at Chebyshev nodes by
  // a degree-5 polynomial sum_k c_k u'^k. Then sum over covered pixels = sum_k c_k S_k with
  // S_k = sum_covered u'^k, which per row expands binomially into column sums of X'^(2m): differences of
  // prefix tables over the runs of covered bits. S_k does not depend on the cone, so a wholly covered row
  // adds its tabled S_k; empty rows add nothing. The constant (2h/N)^2 cancels in the ratio.
  const std::array<double, kTerms>& c = weightCoefficients();
  std::array<double, kTerms> S{};
  for (int j = 0; j < m_n; ++j) {
    if (m_rowFull[j]) {
      const double* rm = &m_rowMoments[size_t(j) * kTerms];
      for (int k = 0; k < kTerms; ++k) S[k] += rm[k];
      continue;
    }
    const uint64_t* row = &m_bits[size_t(j) * m_words];
    std::array<double, kTerms> q{};
    bool any = false;
    forEachRun(row, m_words, [&](int i0, int i1) {
      const double* p0 = &m_prefix[size_t(i0) * kTerms];
      const double* p1 = &m_prefix[size_t(i1) * kTerms];
      for (int m = 0; m < kTerms; ++m) q[m] += p1[m] - p0[m];
      any = true;
    });
    if (any) expandRow(m_rowY2[j], q, S);
  }
  return coveredShare(c, S);
}

double ConeBuffer::coveredShare(const std::array<double, kTerms>& c, const std::array<double, kTerms>& S) const {
  double num = 0, den = 0;
  for (int k = 0; k < kTerms; ++k) {
    num += c[k] * S[k];
    den += c[k] * m_discMoments[k];
  }
  return std::clamp(num / den, 0.0, 1.0);
}

double ConeBuffer::blockedFractionReference() const {
  if (!m_any) return 0.0;
  if (isFull()) return 1.0;
  const double h = m_view.spread();
  if (!(h <= kPolynomialMaxSpread)) return blockedFractionExact();

  // §4 Solid-angle weights. With X' = 2X, Y' = 2Y and u' = X'^2 + Y'^2 in [0, 1], a light pixel's solid
  // angle is (2h/N)^2 f(u'), f(u') = (1 + h^2 u')^(-3/2). Per cone, f is interpolated at Chebyshev nodes by
  // a degree-5 polynomial sum_k c_k u'^k. Then sum over covered pixels = sum_k c_k S_k with
  // S_k = sum_covered u'^k, which per row expands binomially into column sums of X'^(2m): differences of
  // prefix tables over the runs of covered bits. The constant (2h/N)^2 cancels in the ratio.
  std::array<double, kTerms> fv, c{};
  for (int l = 0; l < kTerms; ++l) fv[l] = weightOf(h * h, m_nodes[l]);
  for (int k = 0; k < kTerms; ++k)
    for (int l = 0; l < kTerms; ++l) c[k] += m_vinv[k * kTerms + l] * fv[l];

  std::array<double, kTerms> S{};
  for (int j = 0; j < m_n; ++j) {
    const uint64_t* row = &m_bits[size_t(j) * m_words];
    std::array<double, kTerms> q{};
    bool any = false;
    forEachRun(row, m_words, [&](int i0, int i1) {
      const double* p0 = &m_prefix[size_t(i0) * kTerms];
      const double* p1 = &m_prefix[size_t(i1) * kTerms];
      for (int m = 0; m < kTerms; ++m) q[m] += p1[m] - p0[m];
      any = true;
    });
    if (!any) continue;
    std::array<double, kTerms> yp;
    yp[0] = 1;
    for (int k = 1; k < kTerms; ++k) yp[k] = yp[k - 1] * m_rowY2[j];
    for (int k = 0; k < kTerms; ++k) {
      double acc = 0;
      for (int m = 0; m <= k; ++m) acc += kBinomial[k][m] * yp[k - m] * q[m];
      S[k] += acc;
    }
  }
  return coveredShare(c, S);
}

template <class Weight>
ConeBuffer::PixelSums ConeBuffer::sumOverLightPixels(const Weight& weight) const {
  PixelSums s;
  for (int j = 0; j < m_n; ++j) {
    const double y = 2 * m_view.pixelCenter(j);
    for (int i = m_discLo[j]; i < m_discHi[j]; ++i) {
      const double w = weight(i, j, 2 * m_view.pixelCenter(i), y);
      s.total += w;
      (isCovered(i, j) ? s.covered : s.uncovered) += w;
    }
  }
  return s;
}

double ConeBuffer::blockedFractionExact() const {
  if (!m_any) return 0.0;
  if (isFull()) return 1.0;
  const double h2 = m_view.spread() * m_view.spread();
  const PixelSums s = sumOverLightPixels([&](int i, int j, double, double) {
    return weightOf(h2, 4 * m_view.pixelCenter(i) * m_view.pixelCenter(i) + m_rowY2[j]);
  });
  return std::clamp(s.covered / s.total, 0.0, 1.0);
}

namespace {

/// Clips the columns [lo, hi) of a row to those where L = a X' + lin > 0 (X' = 2X, the columns' centres X in
/// [-1, 1] over n columns): X > -lin / (2a) for a > 0, X < -lin / (2a) for a < 0. False when none is left.
bool clipToFacing(double a, double lin, int n, int& lo, int& hi) {
  if (lo >= hi) return false;
  if (a == 0) return lin > 0;
  int p0, p1;
  const double x0 = -lin / (2 * a);
  if (a > 0) spanOfInterval(std::min(x0, 1.0), 1.0, n, p0, p1);
  else spanOfInterval(-1.0, std::max(x0, -1.0), n, p0, p1);
  lo = std::max(lo, p0), hi = std::min(hi, p1);
  return lo < hi;
}

}  // namespace

double ConeBuffer::visibleCosineFraction(const Vec3d& nLocal) const {
  if (!m_any) return 1.0;
  if (isFull()) return 0.0;
  // A light pixel's direction is d = (h X', h Y', 1) with X' = 2X, Y' = 2Y; its solid angle is proportional to
  // |d|^-3 and the cosine is (n.d)/|d|, so its weight is max(0, L) g(u'), L = a X' + b Y' + c (a = h n_x,
  // b = h n_y, c = n_z), g(u') = (1 + h^2 u')^(-2), u' = X'^2 + Y'^2 in [0, 1].
  const double h = m_view.spread();
  if (!(h <= kPolynomialMaxSpread)) return visibleCosineFractionExact(nLocal);
  const double a = nLocal.x * h, b = nLocal.y * h, c = nLocal.z;
  // The sums reduce to moments, as in blockedFraction: g is interpolated by a degree-5 polynomial per cone, so a
  // run of columns [i0, i1) of row j adds sum_k c_k (L_j S_k + a R_k) with S_k, R_k the run's moments of u'^k and
  // X' u'^k (prefix tables of X'^(2m) and X'^(2m+1), expanded binomially with Y'^2). L > 0 on one contiguous range
  // of columns per row (L is linear in X'), so max(0, L) is exact: every run is clipped to that range.
  std::array<double, kTerms> fv, cg{};
  for (int l = 0; l < kTerms; ++l) {
    const double q = 1.0 / (1.0 + h * h * m_nodes[l]);
    fv[l] = q * q;
  }
  for (int k = 0; k < kTerms; ++k)
    for (int l = 0; l < kTerms; ++l) cg[k] += m_vinv[k * kTerms + l] * fv[l];
  double total = 0, covered = 0;
  for (int j = 0; j < m_n; ++j) {
    int lo = m_discLo[j], hi = m_discHi[j];
    const double lin = b * 2 * m_view.pixelCenter(j) + c;
    if (!clipToFacing(a, lin, m_n, lo, hi)) continue;
    const auto runSum = [&](int i0, int i1, std::array<double, kTerms>& qe, std::array<double, kTerms>& qo) {
      const size_t k0 = size_t(i0) * kTerms, k1 = size_t(i1) * kTerms;
      for (int m = 0; m < kTerms; ++m) {
        qe[m] += m_prefix[k1 + m] - m_prefix[k0 + m];
        qo[m] += m_prefixOdd[k1 + m] - m_prefixOdd[k0 + m];
      }
    };
    // sum_k cg_k (lin S_k + a So_k) with S, So the row's expansions (expandRow) of the column sums qe, qo: linear
    // in them, so sum_m (lin qe_m + a qo_m) G_m with G_m = sum_{k >= m} cg_k binom(k, m) Y'^(2(k - m)), per row.
    const auto weightOfMoments = [&](const std::array<double, kTerms>& qe, const std::array<double, kTerms>& qo) {
      std::array<double, kTerms> yp;
      yp[0] = 1;
      for (int k = 1; k < kTerms; ++k) yp[k] = yp[k - 1] * m_rowY2[j];
      double w = 0;
      for (int m = 0; m < kTerms; ++m) {
        double g = 0;
        for (int k = m; k < kTerms; ++k) g += cg[k] * kBinomial[k][m] * yp[k - m];
        w += g * (lin * qe[m] + a * qo[m]);
      }
      return w;
    };
    double rowTotal = 0;
    if (lo == m_discLo[j] && hi == m_discHi[j]) {  // the whole row: its moments are tabled
      const double* se = &m_rowMoments[size_t(j) * kTerms];
      const double* so = &m_rowMomentsOdd[size_t(j) * kTerms];
      for (int k = 0; k < kTerms; ++k) rowTotal += cg[k] * (lin * se[k] + a * so[k]);
    } else {
      std::array<double, kTerms> te{}, to{};
      runSum(lo, hi, te, to);
      rowTotal = weightOfMoments(te, to);
    }
    total += rowTotal;
    if (m_rowFull[j]) {
      covered += rowTotal;
      continue;
    }
    std::array<double, kTerms> qe{}, qo{};
    bool any = false;
    forEachRun(&m_bits[size_t(j) * m_words], m_words, [&](int i0, int i1) {
      i0 = std::max(i0, lo), i1 = std::min(i1, hi);
      if (i0 >= i1) return;
      runSum(i0, i1, qe, qo);
      any = true;
    });
    if (any) covered += weightOfMoments(qe, qo);
  }
  return total > 0 ? std::clamp(1.0 - covered / total, 0.0, 1.0) : 0.0;
}

double ConeBuffer::visibleCosineFractionExact(const Vec3d& nLocal) const {
  if (!m_any) return 1.0;
  if (isFull()) return 0.0;
  const double h = m_view.spread(), h2 = h * h;
  const double a = nLocal.x * h, b = nLocal.y * h, c = nLocal.z;
  const PixelSums s = sumOverLightPixels([&](int, int, double x, double y) {
    const double q = 1.0 / (1.0 + h2 * (x * x + y * y));
    return std::max(0.0, a * x + (b * y + c)) * q * q;
  });
  return s.total > 0 ? std::min(1.0, s.uncovered / s.total) : 0.0;
}

double ConeBuffer::visibleLobeFraction(const Vec3d& axisLocal, double exponent, const Vec3d& ngLocal) const {
  if (!m_any) return 1.0;
  if (isFull()) return 0.0;
  // A pixel's direction d = (h X', h Y', 1) has solid angle ~ |d|^-3 and lobe cosine (axis.d) / |d|. The weights are
  // taken relative to the largest cosine any direction of the cone (half-angle atan(h sqrt 2) at the corners) can
  // have, cos(max(0, angle(axis, cone axis) - that)), so that sharp lobes do not underflow.
  const double h = m_view.spread(), h2 = h * h;
  const double toAxis = std::acos(std::clamp(axisLocal.z, -1.0, 1.0));
  const double nearest = std::max(0.0, toAxis - std::atan(h * std::sqrt(2.0)));
  const double logRef = std::log(std::max(1e-300, std::cos(nearest)));
  // Pixels whose weight is below e^-40 of that largest one are left out (and cost no logarithm); the rest take
  // float arithmetic (relative error ~1e-6 in a weight).
  const double cosMin = std::exp(logRef - 40 / std::max(exponent, 1e-9));
  const float e = float(exponent), logRefF = float(logRef);
  const PixelSums s = sumOverLightPixels([&](int, int, double x, double y) {
    const double ad = axisLocal.x * h * x + (axisLocal.y * h * y + axisLocal.z);
    if (!(ad > 0) || !(ngLocal.x * h * x + (ngLocal.y * h * y + ngLocal.z) > 0)) return 0.0;
    const double q = 1.0 / (1.0 + h2 * (x * x + y * y)), sq = std::sqrt(q);
    if (!(ad * sq > cosMin)) return 0.0;
    return double(std::exp(e * (std::log(float(ad * sq)) - logRefF))) * q * sq;
  });
  return s.total > 0 ? std::min(1.0, s.uncovered / s.total) : visibleFraction();
}

}  // namespace ct
