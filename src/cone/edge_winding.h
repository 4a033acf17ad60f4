// Scan-line edge-flag fill with the non-zero winding rule, for the silhouette edges of a cone buffer.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cone/raster.h"

namespace ct {

/// Winding numbers of the pixel centres of an N x N buffer, accumulated from directed edges in snapped fixed-point
/// pixel units (FixedPoint). The winding of a centre c is the signed count of edges crossing the ray from c towards
/// +x (+1 for an edge going up, -1 going down). Ties follow the triangle rasteriser's top-left rule exactly: the
/// sample is taken at c + (eps, -eps^2), so an edge through c counts as lying to its left and a vertex at the height
/// of c as lying above it. Hence the winding of a triangle's three edges is +-1 exactly on the centres that
/// TriangleSpans covers and 0 elsewhere, and summing the edges of many triangles sums their coverage; an edge drawn
/// in both directions cancels bit for bit.
///
/// Per row, a crossing adds its sign to the row's start value (the winding at the far left, counted along +x) and an
/// event at the first column it no longer counts for; rows are resolved by sorting their few events.
///
/// The same winding is counted along -x (negated: the crossings of a row by a set of closed outlines sum to 0), so
/// an edge may instead be added `leftward`: then the parts of the outlines right of the buffer may be left out, and
/// parts left of it count (addBeyondGuard). Each mesh picks the side where less of it lies outside the buffer.
class EdgeWinding {
 public:
  /// Prepares for an n x n buffer (allocates once per n).
  void resize(int n);
  /// Forgets every edge (cost proportional to the rows touched since the last clear).
  void clear();
  bool empty() const { return m_touched.empty(); }

  /// The edge a -> b, counted `multiplicity` times (negative: the other direction), along -x when `leftward`.
  void addSegment(const FixedPoint& a, const FixedPoint& b, int multiplicity, bool leftward);
  /// An edge from height y0 to height y1 lying to the right of every pixel centre (or to the left, when `leftward`):
  /// a part of an outline beyond the buffer's guard band on that side, of which only the rows it crosses matter
  /// (ConeBuffer::addEdge chooses its heights).
  void addBeyondGuard(int64_t y0, int64_t y1, int multiplicity, bool leftward);

  /// Calls visit(j, i0, i1) for the maximal runs [i0, i1) of row j whose winding is not zero.
  template <class Visit>
  void forEachCoveredRun(Visit&& visit);

 private:
  struct Event {
    int column;  ///< first column the crossing no longer counts for, in [1, n)
    int sign;
  };
  /// Rows j whose centre height lies in (min(y0, y1), max(y0, y1)]: the rows [j0, j1) an edge crosses.
  void rowsCrossed(int64_t y0, int64_t y1, int& j0, int& j1) const;
  void touch(int j);
  /// One crossing of row j, counting for the columns i < k (sign s along +x; along -x: -s for i >= k).
  void addCrossing(int j, int64_t k, int sign, bool leftward);

  int m_n = 0;
  std::vector<int> m_start;                 ///< winding at the far left of each row
  std::vector<std::vector<Event>> m_events;  ///< per row
  std::vector<uint8_t> m_isTouched;
  std::vector<int> m_touched;
};

template <class Visit>
void EdgeWinding::forEachCoveredRun(Visit&& visit) {
  for (const int j : m_touched) {
    std::vector<Event>& ev = m_events[j];
    std::sort(ev.begin(), ev.end(), [](const Event& x, const Event& y) { return x.column < y.column; });
    // Columns [from, to) between consecutive events share the winding w; runs of w != 0 are merged.
    int w = m_start[j], from = 0, runStart = -1;
    for (size_t k = 0; k <= ev.size(); ++k) {
      const int to = k < ev.size() ? ev[k].column : m_n;
      if (to > from) {
        if (w != 0 && runStart < 0) runStart = from;
        if (w == 0 && runStart >= 0) {
          visit(j, runStart, from);
          runStart = -1;
        }
        from = to;
      }
      if (k < ev.size()) w -= ev[k].sign;
    }
    if (runStart >= 0) visit(j, runStart, m_n);
  }
}

}  // namespace ct
