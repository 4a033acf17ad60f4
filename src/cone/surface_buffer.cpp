#include "cone/surface_buffer.h"

#include <algorithm>
#include <cmath>

namespace ct {
namespace {

/// Guard band of the triangle clipper, in pixels outside the buffer on every side (as the shadow buffer).
constexpr double kGuardPixels = 1.0;

}  // namespace

SurfaceBuffer::SurfaceBuffer(int resolution) {
  m_n = std::clamp(resolution, kMinResolution, kMaxResolution);
  m_depth.assign(size_t(m_n) * m_n, INFINITY);
  m_ids.assign(size_t(m_n) * m_n, kBackground);
  m_discLo.assign(m_n, 0);
  m_discHi.assign(m_n, 0);
  m_rowLo.assign(m_n, m_n);
  m_rowHi.assign(m_n, 0);
  m_spanLo.assign(m_n, 0);
  m_spanHi.assign(m_n, 0);
  m_partials.reserve(4 * size_t(m_n));
  m_items.reserve(64);
  Cone unit;
  unit.spread = 1;
  m_view.set(unit, m_n);
  m_discPixels = 0;
  for (int j = 0; j < m_n; ++j) {
    int lo = m_n, hi = 0;
    for (int i = 0; i < m_n; ++i)
      if (m_view.inDisc(i, j)) {
        lo = std::min(lo, i);
        hi = i + 1;
      }
    m_discLo[j] = lo < hi ? lo : 0;
    m_discHi[j] = lo < hi ? hi : 0;
    m_discPixels += std::max(0, hi - lo);
  }
  reset(unit);
}

void SurfaceBuffer::reset(const Cone& cone) {
  m_view.set(cone, m_n);
  m_clip.set(m_view, 0.5 + kGuardPixels / m_n);
  m_pixelScale = 0.5 * m_n / m_view.spread();
  std::fill(m_depth.begin(), m_depth.end(), INFINITY);
  std::fill(m_ids.begin(), m_ids.end(), kBackground);
  std::fill(m_rowLo.begin(), m_rowLo.end(), m_n);
  std::fill(m_rowHi.begin(), m_rowHi.end(), 0);
  m_items.clear();
  m_partials.clear();
}

int SurfaceBuffer::coveredPixels() const {
  int n = 0;
  for (uint32_t id : m_ids) n += id != kBackground;
  return n;
}

inline bool SurfaceBuffer::write(int i, int j, double z, uint32_t id) {
  if (!(z >= m_view.zNear() && z <= m_view.zFar())) return false;
  float& d = m_depth[size_t(j) * m_n + i];
  const float zf = static_cast<float>(z);
  if (!(zf < d)) return false;
  d = zf;
  m_ids[size_t(j) * m_n + i] = id;
  return true;
}

uint32_t SurfaceBuffer::push(const SurfaceItem& item) {
  m_items.push_back(item);
  return static_cast<uint32_t>(m_items.size() - 1);
}

bool SurfaceBuffer::finish(bool won) {
  if (!won) m_items.pop_back();  // nothing refers to it: keep the list to the items that show
  return won;
}

bool SurfaceBuffer::drawTriangle(const Vec3& a, const Vec3& b, const Vec3& c, const SurfaceItem& item) {
  if (!isFinite(a) || !isFinite(b) || !isFinite(c)) return false;
  ClipPolygon poly;
  poly.v[0] = m_view.toLocal(a);
  poly.v[1] = m_view.toLocal(b);
  poly.v[2] = m_view.toLocal(c);
  poly.count = 3;
  // The plane n.q = k of the triangle (cone-local), for exact per-pixel depth.
  const Vec3d n = cross(poly.v[1] - poly.v[0], poly.v[2] - poly.v[0]);
  const double k = dot(n, poly.v[0]);
  if (!(std::fabs(k) > 0)) return false;  // plane through the apex: seen edge-on, no area
  // §4 Trivial reject by outcodes, else clip in 3D before projecting (the shadow buffer's Figure 11 fix).
  const uint32_t c0 = m_clip.outcode(poly.v[0]), c1 = m_clip.outcode(poly.v[1]), c2 = m_clip.outcode(poly.v[2]);
  if (c0 & c1 & c2) return false;
  if ((c0 | c1 | c2) != 0 && m_clip.clip(poly, c0 | c1 | c2) < 3) return false;

  FixedPoint fp[ClipPolygon::kMaxVertices];
  const double half = 0.5 * m_n;
  for (int v = 0; v < poly.count; ++v) {
    const double s = m_pixelScale / poly.v[v].z;
    fp[v] = snapToFixed(half + poly.v[v].x * s, half + poly.v[v].y * s);
  }
  const uint32_t id = push(item);
  const double twoH = 2 * m_view.spread();
  bool won = false;
  for (int f = 1; f + 1 < poly.count; ++f) {
    TriangleSpans tri;
    if (!tri.setup(fp[0], fp[f], fp[f + 1], m_n, m_n)) continue;
    for (int j = tri.rowBegin(); j < tri.rowEnd(); ++j) {
      int i0, i1;
      tri.span(j, i0, i1);
      i0 = std::max(i0, m_discLo[j]);
      i1 = std::min(i1, m_discHi[j]);
      // Depth along w = (2hX, 2hY, 1): z = k / (n.w), with n.w affine in X along the row.
      const double rowTerm = n.y * twoH * m_view.pixelCenter(j) + n.z;
      bool rowWon = false;
      for (int i = i0; i < i1; ++i) {
        const double nw = n.x * twoH * m_view.pixelCenter(i) + rowTerm;
        rowWon |= write(i, j, k / nw, id);
      }
      if (rowWon) cover(j, i0, i1);
      won |= rowWon;
    }
  }
  return finish(won);
}

bool SurfaceBuffer::drawSphere(const Vec3& center, float radius, const SurfaceItem& item) {
  if (!isFinite(center) || !(radius > 0) || !std::isfinite(radius)) return false;
  const Vec3d m = m_view.toLocal(center);
  const double r = radius;
  if (m.z + r < m_view.zNear() || m.z - r > m_view.zFar()) return false;
  const double k = dot(m, m) - r * r;  // > 0: apex outside the sphere
  const double s = 2 * m_view.spread();
  const uint32_t id = push(item);
  bool won = false;
  // §4 Per row, w = (sX, sY, 1) meets the sphere iff (w.m)^2 - k (w.w) >= 0: a quadratic in X. Where its
  // solution is one bounded interval (an ellipse row) only that span is visited; otherwise the whole row, with
  // the discriminant tested per pixel.
  const double alpha = s * m.x;
  const double A = alpha * alpha - k * s * s;
  for (int j = 0; j < m_n; ++j) {
    const double Y = m_view.pixelCenter(j);
    const double beta = s * Y * m.y + m.z;
    const double gamma = s * s * Y * Y + 1;
    const double B = 2 * alpha * beta, C = beta * beta - k * gamma;
    int i0 = m_discLo[j], i1 = m_discHi[j];
    if (A < 0) {
      const double D = B * B - 4 * A * C;
      if (D < 0) continue;
      const double sq = std::sqrt(D);
      int a0, a1;
      spanOfInterval((-B + sq) / (2 * A), (-B - sq) / (2 * A), m_n, a0, a1);
      // Widen by a pixel each side: the per-pixel test below decides, so rounding here never loses a pixel.
      i0 = std::max(i0, a0 - 1);
      i1 = std::min(i1, a1 + 1);
    }
    bool rowWon = false;
    for (int i = i0; i < i1; ++i) {
      const double X = m_view.pixelCenter(i);
      const double wm = alpha * X + beta;        // w.m
      const double ww = s * s * X * X + gamma;   // w.w
      const double disc = wm * wm - k * ww;
      if (disc < 0) continue;
      const double sq = std::sqrt(disc);
      // Stable roots of ww z^2 - 2 wm z + k = 0 (z = depth: w.z = 1).
      const double q = wm + std::copysign(sq, wm);
      double z;
      if (k > 0 && q > 0) {
        // Apex outside, sphere ahead: k/q is the nearer root; the farther one only when it is clipped.
        z = k / q;
        if (!(z >= m_view.zNear())) z = q / ww;
      } else {
        double z0 = q != 0 ? k / q : 0.0, z1 = q / ww;
        if (z0 > z1) std::swap(z0, z1);
        z = z0 >= m_view.zNear() ? z0 : z1;
      }
      rowWon |= write(i, j, z, id);
    }
    if (rowWon) cover(j, i0, i1);
    won |= rowWon;
  }
  return finish(won);
}

namespace {

/// Depth along a pixel's direction w of the light sphere's point it shows: its nearer intersection in front of the
/// near plane, else its farther one; where the direction misses the sphere (an outline pixel), the direction's
/// point nearest the centre. wm = w.m, ww = w.w, disc = wm^2 - k ww, k = |m|^2 - r^2 (m the centre).
double lightDepth(double wm, double ww, double disc, double k, double zNear) {
  if (disc < 0) return wm / ww;
  const double q = wm + std::copysign(std::sqrt(disc), wm);
  double z0 = q != 0 ? k / q : 0.0, z1 = q / ww;
  if (z0 > z1) std::swap(z0, z1);
  return z0 >= zNear ? z0 : z1;
}

}  // namespace

void SurfaceBuffer::lightRowSpans(const Vec3d& m, double k, double alpha, double A) {
  const double s = 2 * m_view.spread();
  for (int j = 0; j < m_n; ++j) {
    const double Y = m_view.pixelCenter(j);
    const double beta = s * Y * m.y + m.z, gamma = s * s * Y * Y + 1;
    const double B = 2 * alpha * beta, C = beta * beta - k * gamma;
    const double D = B * B - 4 * A * C;
    m_spanLo[j] = m_n;
    m_spanHi[j] = 0;
    if (D < 0) continue;
    const double sq = std::sqrt(D);
    int a0, a1;
    spanOfInterval((-B + sq) / (2 * A), (-B - sq) / (2 * A), m_n, a0, a1);
    m_spanLo[j] = a0 - 2;
    m_spanHi[j] = a1 + 2;
  }
}

bool SurfaceBuffer::drawLight(const Vec3& center, float radius, const SurfaceItem& item) {
  if (!isFinite(center) || !(radius > 0) || !std::isfinite(radius)) return false;
  const Vec3d m = m_view.toLocal(center);
  const double r = radius;
  if (m.z + r < m_view.zNear() || m.z - r > m_view.zFar()) return false;
  const double k = dot(m, m) - r * r;
  const double s = 2 * m_view.spread();
  const double alpha = s * m.x;
  const double A = alpha * alpha - k * s * s;
  // The outline is the ellipse disc(X, Y) = (w.m)^2 - k (w.w) = 0; only a bounded one (apex outside, A < 0) gets
  // the ramp, anything else is drawn point-sampled.
  if (!(k > 0) || !(A < 0) || m.z <= 0) return drawSphere(center, radius, item);
  // Rows: the ellipse's spans, each row taking the union with both neighbours' (the top and bottom rows of the
  // outline lie in rows whose centre line misses the ellipse).
  lightRowSpans(m, k, alpha, A);
  const double mm = dot(m, m);
  const double side = s / m_n;  // pixel side on the plane z = 1
  // A unit-width ramp across a circle's edge covers pi (R^2 + 1/12) pixels instead of pi R^2 (R in pixels,
  // whatever R): the ramp uses the radius sqrt(R^2 - 1/12) so that the area is right; a light below
  // 1/sqrt(12) pixels gets the ramp of a point, its shares scaled by the area ratio 12 R^2.
  const double centreAngle = side / std::pow(mm / (m.z * m.z), 0.75);  // pixel angle towards the centre
  const double rPixels = std::asin(std::min(1.0, r / std::sqrt(mm))) / centreAngle;
  const double capAngle = centreAngle * std::sqrt(std::max(0.0, rPixels * rPixels - 1.0 / 12));
  const double shareScale = std::min(1.0, 12 * rPixels * rPixels);
  const uint32_t id = push(item);
  bool won = false, partial = false;
  int prevLo = m_n, prevHi = 0;
  for (int j = 0; j < m_n; ++j) {
    int lo = std::min(prevLo, m_spanLo[j]), hi = std::max(prevHi, m_spanHi[j]);
    if (j + 1 < m_n) {
      lo = std::min(lo, m_spanLo[j + 1]);
      hi = std::max(hi, m_spanHi[j + 1]);
    }
    prevLo = m_spanLo[j];
    prevHi = m_spanHi[j];
    lo = std::max(lo, m_discLo[j]);
    hi = std::min(hi, m_discHi[j]);
    if (lo >= hi) continue;
    const double Y = m_view.pixelCenter(j);
    const double beta = s * Y * m.y + m.z, gamma = s * s * Y * Y + 1;
    bool rowWon = false;
    for (int i = lo; i < hi; ++i) {
      const double X = m_view.pixelCenter(i);
      const double wm = alpha * X + beta, ww = s * s * X * X + gamma;
      const double disc = wm * wm - k * ww;
      // Signed angular distance of the pixel's direction inside the light's cap, in units of the pixel's
      // angular size (the square root of its solid angle): exact for any cap size, where a linearisation of
      // disc in the image overestimates sub-pixel lights up to twofold.
      const double cross = std::sqrt(std::max(0.0, ww * mm - wm * wm));
      const double inside = capAngle - std::atan2(cross, wm);
      const double pixelAngle = side / std::pow(ww, 0.75);
      const double share = std::clamp(0.5 + inside / pixelAngle, 0.0, 1.0) * shareScale;
      if (share <= 0) continue;
      const double z = lightDepth(wm, ww, disc, k, m_view.zNear());
      if (share >= 1) {
        rowWon |= write(i, j, z, id);
        continue;
      }
      const size_t p = size_t(j) * m_n + i;
      if (!(z >= m_view.zNear() && z <= m_view.zFar()) || !(static_cast<float>(z) < m_depth[p])) continue;
      m_partials.push_back({uint32_t(p), static_cast<float>(share), id});
      partial = true;
    }
    if (rowWon) cover(j, lo, hi);
    won |= rowWon;
  }
  return finish(won || partial);
}

bool SurfaceBuffer::drawPlane(const Vec3& point, const Vec3& unitNormal, const SurfaceItem& item) {
  if (!isFinite(point) || !isFinite(unitNormal)) return false;
  const Vec3d p = m_view.toLocal(point);
  Vec3d n = m_view.dirToLocal(unitNormal);
  double s = -dot(n, p);
  if (!(std::fabs(s) > 0)) return false;
  if (s < 0) {
    n = n * -1.0;
    s = -s;
  }
  // §4 w = (2hX, 2hY, 1) meets the plane at depth s / L, L = -n.w (> 0 for directions towards the plane).
  const uint32_t id = push(item);
  const double twoH = 2 * m_view.spread();
  bool won = false;
  for (int j = 0; j < m_n; ++j) {
    const double rowTerm = -(n.y * twoH * m_view.pixelCenter(j) + n.z);
    bool rowWon = false;
    for (int i = m_discLo[j]; i < m_discHi[j]; ++i) {
      const double L = rowTerm - n.x * twoH * m_view.pixelCenter(i);
      if (L > 0) rowWon |= write(i, j, s / L, id);
    }
    if (rowWon) cover(j, m_discLo[j], m_discHi[j]);
    won |= rowWon;
  }
  return finish(won);
}

PhongLobeLayout::PhongLobeLayout(int resolution) {
  m_n = std::clamp(resolution, SurfaceBuffer::kMinResolution, SurfaceBuffer::kMaxResolution);
  const int n = m_n;
  // Pixel centre X = (i + 0.5)/N - 0.5 = a / (2N) with a = 2i + 1 - N; the disc test X^2 + Y^2 <= 1/4 is
  // a^2 + b^2 <= N^2, exact in integers (as ConeView::inDisc, whose doubles are exact for these values).
  std::vector<int32_t> classOfR2(size_t(2) * n * n + 1, -1);
  m_classOf.assign(size_t(n) * n, -1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = 2 * i + 1 - n, b = 2 * j + 1 - n;
      const uint32_t r2 = uint32_t(a * a + b * b);
      if (r2 > uint32_t(n * n)) continue;
      int32_t& c = classOfR2[r2];
      if (c < 0) {
        c = int32_t(m_r2.size());
        m_r2.push_back(r2);
        m_count.push_back(0);
      }
      ++m_count[c];
      m_classOf[size_t(j) * n + i] = c;
    }
  m_w.resize(m_r2.size());
}

double PhongLobeLayout::fill(double spread, double exponent, float* out) {
  // w = dOmega (e+1)/(2 pi) cos^e with dOmega = (2h/N)^2 / (1 + r2)^(3/2) and cos = (1 + r2)^(-1/2),
  // r2 = 4 h^2 (X^2 + Y^2) = h^2 (a^2 + b^2) / N^2: one exp and log1p per class.
  const double side = 2 * spread / m_n;
  const double norm = side * side * (exponent + 1) / (2 * kPiD);
  const double k = spread * spread / (double(m_n) * m_n);
  const double power = -0.5 * (exponent + 3);
  double sum = 0;
  for (size_t c = 0; c < m_r2.size(); ++c) {
    m_w[c] = norm * std::exp(power * std::log1p(k * m_r2[c]));
    sum += m_w[c] * m_count[c];
  }
  // Exact mass inside the half-angle: 1 - cos^(e+1), cos = 1 / sqrt(1 + h^2).
  const double mass = -std::expm1(-0.5 * (exponent + 1) * std::log1p(spread * spread));
  const double scale = sum > 0 ? mass / sum : 0.0;
  for (size_t c = 0; c < m_r2.size(); ++c) m_w[c] *= scale;
  const size_t pixels = size_t(m_n) * m_n;
  for (size_t p = 0; p < pixels; ++p) {
    const int32_t c = m_classOf[p];
    out[p] = c >= 0 ? static_cast<float>(m_w[c]) : 0.0f;
  }
  return mass;
}

double phongLobeWeights(int resolution, double spread, double exponent, float* out) {
  PhongLobeLayout layout(resolution);
  return layout.fill(spread, exponent, out);
}

}  // namespace ct
