// Watertight scan conversion for the cone buffer (paper §4): for each row, the covered span of pixel
// centres. Triangles use snapped fixed-point vertices, exact integer edge functions and the top-left fill
// rule; conics and half-planes (spheres, infinite planes) use the helper that turns a real interval of X
// into a span of pixel centres. The same span generator serves the shadow buffer and, with the
// barycentrics below, a colour/depth buffer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ct {

/// Sub-pixel precision of snapped vertices: coordinates are int64 in units of 2^-kSubpixelBits pixels.
inline constexpr int kSubpixelBits = 16;
inline constexpr int64_t kSubpixelOne = int64_t(1) << kSubpixelBits;
inline constexpr int64_t kSubpixelHalf = kSubpixelOne / 2;

/// A snapped vertex in pixel units (pixel (i, j)'s centre is at ((i + 0.5), (j + 0.5)) * 2^16).
struct FixedPoint {
  int64_t x = 0, y = 0;
};

/// Rounds a position in pixel units (|u|, |v| <= 4096) to the fixed-point grid (ties away from zero).
inline FixedPoint snapToFixed(double u, double v) {
  const double su = u * double(kSubpixelOne), sv = v * double(kSubpixelOne);
  return {static_cast<int64_t>(su + (su >= 0 ? 0.5 : -0.5)), static_cast<int64_t>(sv + (sv >= 0 ? 0.5 : -0.5))};
}

/// floor(a / b) for b > 0, exact for |a|, b < 2^53 (a double division corrected by exact integer checks).
inline int64_t floorDiv(int64_t a, int64_t b) {
  int64_t q = static_cast<int64_t>(double(a) / double(b));
  while (q * b > a) --q;
  while ((q + 1) * b <= a) ++q;
  return q;
}
/// ceil(a / b) for b > 0.
inline int64_t ceilDiv(int64_t a, int64_t b) { return -floorDiv(-a, b); }

/// Pixel centres i + 0.5 (in normalised image units x_i = (i + 0.5)/n - 0.5) inside the closed real
/// interval [xlo, xhi], as the half-open span [i0, i1) clamped to [0, n). Empty (i0 >= i1) for NaN input.
inline void spanOfInterval(double xlo, double xhi, int n, int& i0, int& i1) {
  i0 = 0;
  i1 = 0;
  if (!(xlo <= xhi)) return;
  // Both ends clamped to [-1, n] before they become ints: intervals far beyond either side are empty spans.
  const double a = std::ceil(std::clamp((xlo + 0.5) * n - 0.5, -1.0, double(n)));
  const double b = std::floor(std::clamp((xhi + 0.5) * n - 0.5, -1.0, double(n)));
  i0 = std::max(0, static_cast<int>(a));
  i1 = std::min(n, static_cast<int>(b) + 1);
}

/// Set-up of one triangle with snapped vertices, and its per-row covered spans.
///
/// Sample points are pixel centres. Edge functions E(P) = (B - A) x (P - A) are exact in int64 (vertices
/// within +-4096 pixels, i.e. 2^28 sub-pixel units). The triangle is reordered counter-clockwise (y up), so either input
/// winding covers the same pixels. Top-left rule (y up, CCW): a pixel centre exactly on an edge is covered
/// only when the edge is a "left" edge (dy < 0) or a "top" edge (dy == 0, dx < 0); equivalently, every
/// sample is nudged by (+eps, -eps^2). Two triangles sharing an edge traverse it in opposite directions,
/// so exactly one of them owns any centre on it, and a centre on a shared vertex is owned exactly once.
class TriangleSpans {
 public:
  /// Prepares the triangle for a width x height buffer; false when its snapped area is zero (draws nothing)
  /// or no pixel row centre lies within its vertical extent.
  bool setup(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c, int width, int height);

  /// Rows [rowBegin, rowEnd) that may hold covered pixel centres.
  int rowBegin() const { return m_row0; }
  int rowEnd() const { return m_row1; }

  /// Covered pixel centres of row j as the half-open span [i0, i1), clamped to [0, width); i0 >= i1 when
  /// the row holds none.
  void span(int j, int& i0, int& i1) const {
    int64_t lo = 0, hi = m_width;
    for (int k = 0; k < 3; ++k) {
      const Edge& e = m_edges[k];
      const int64_t c = e.c0 + int64_t(j) * e.cStep;
      // Inside iff dy * 2^S * i <= c.
      if (e.dy > 0) {
        hi = std::min(hi, floorDiv(c, e.dy * kSubpixelOne) + 1);
      } else if (e.dy < 0) {
        lo = std::max(lo, ceilDiv(-c, -e.dy * kSubpixelOne));
      } else if (c < 0) {
        hi = lo;
      }
    }
    i0 = static_cast<int>(std::clamp<int64_t>(lo, 0, m_width));
    i1 = static_cast<int>(std::clamp<int64_t>(hi, 0, m_width));
  }

  /// Calls visit(j, i0, i1) for every row j in [j0, j1) within [rowBegin, rowEnd) whose span is non-empty,
  /// with exactly the span [i0, i1) that span(j) returns. The edge bounds are stepped from row to row by exact
  /// integer quotient/remainder updates (floor(c / D) with c growing by cStep per row), so a call costs two
  /// divisions per edge instead of one per edge per row.
  template <class Visit>
  void forEachSpan(int j0, int j1, Visit&& visit) const;

  /// Twice the (positive) area in sub-pixel units squared.
  int64_t doubleArea() const { return m_area2; }
  /// Vertex k in counter-clockwise order (the input order, or with the last two swapped: see swapped()).
  const FixedPoint& vertex(int k) const { return m_v[k]; }
  /// True when setup swapped the input's 2nd and 3rd vertices to make the order counter-clockwise.
  bool swapped() const { return m_swapped; }
  /// Barycentric coordinate of CCW vertex k at the centre of pixel (i, j): the edge function of the edge
  /// opposite k divided by twice the area (for interpolating depth or colour).
  double barycentric(int k, int i, int j) const {
    const FixedPoint& a = m_v[(k + 1) % 3];
    const FixedPoint& b = m_v[(k + 2) % 3];
    const int64_t px = i * kSubpixelOne + kSubpixelHalf, py = j * kSubpixelOne + kSubpixelHalf;
    const int64_t e = (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
    return double(e) / double(m_area2);
  }

 private:
  struct Edge {
    int64_t dy = 0;     ///< B.y - A.y
    int64_t c0 = 0;     ///< E(centre of pixel (0, 0)) + bias; E(i, j) = c0 + j * cStep - dy * 2^S * i
    int64_t cStep = 0;  ///< change of the constant per row: dx * 2^S
  };
  Edge m_edges[3];
  FixedPoint m_v[3];
  int64_t m_area2 = 0;
  int m_row0 = 0, m_row1 = 0, m_width = 0;
  bool m_swapped = false;
};

template <class Visit>
void TriangleSpans::forEachSpan(int j0, int j1, Visit&& visit) const {
  j0 = std::max(j0, m_row0);
  j1 = std::min(j1, m_row1);
  if (j0 >= j1) return;
  // Per sloped edge, c(j) = q D + r with 0 <= r < D, D = |dy| 2^S, and cStep = qs D + rs likewise; then
  // c(j + 1) = (q + qs) D + (r + rs) with one conditional carry. A horizontal edge keeps c(j) itself (q).
  int64_t q[3], r[3], qs[3], rs[3], d[3];
  for (int k = 0; k < 3; ++k) {
    const Edge& e = m_edges[k];
    const int64_t c = e.c0 + int64_t(j0) * e.cStep;
    if (e.dy == 0) {
      d[k] = 0;
      q[k] = c;
      qs[k] = e.cStep;
      r[k] = rs[k] = 0;
      continue;
    }
    d[k] = (e.dy > 0 ? e.dy : -e.dy) * kSubpixelOne;
    q[k] = floorDiv(c, d[k]);
    r[k] = c - q[k] * d[k];
    qs[k] = floorDiv(e.cStep, d[k]);
    rs[k] = e.cStep - qs[k] * d[k];
  }
  for (int j = j0; j < j1; ++j) {
    int64_t lo = 0, hi = m_width;
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      const int64_t dy = m_edges[k].dy;
      if (dy > 0) hi = std::min(hi, q[k] + 1);          // floor(c / D) + 1, as span()
      else if (dy < 0) lo = std::max(lo, -q[k]);        // ceil(-c / D) = -floor(c / D)
      else empty |= q[k] < 0;
      q[k] += qs[k];
      r[k] += rs[k];
      if (d[k] != 0 && r[k] >= d[k]) {
        r[k] -= d[k];
        ++q[k];
      }
    }
    if (!empty && lo < hi) visit(j, static_cast<int>(lo), static_cast<int>(hi));
  }
}

}  // namespace ct
