#include "cone/edge_winding.h"

namespace ct {

void EdgeWinding::resize(int n) {
  m_n = n;
  m_start.assign(n, 0);
  m_events.assign(n, {});
  m_isTouched.assign(n, 0);
  m_touched.clear();
  m_touched.reserve(n);
}

void EdgeWinding::clear() {
  for (const int j : m_touched) {
    m_start[j] = 0;
    m_events[j].clear();
    m_isTouched[j] = 0;
  }
  m_touched.clear();
}

void EdgeWinding::touch(int j) {
  if (m_isTouched[j]) return;
  m_isTouched[j] = 1;
  m_touched.push_back(j);
}

void EdgeWinding::rowsCrossed(int64_t y0, int64_t y1, int& j0, int& j1) const {
  // Centre heights cy = j 2^S + 2^(S-1) with lo < cy <= hi.
  const int64_t lo = std::min(y0, y1) - kSubpixelHalf, hi = std::max(y0, y1) - kSubpixelHalf;
  j0 = static_cast<int>(std::clamp<int64_t>((lo >> kSubpixelBits) + 1, 0, m_n));
  j1 = static_cast<int>(std::clamp<int64_t>((hi >> kSubpixelBits) + 1, 0, m_n));
}

void EdgeWinding::addCrossing(int j, int64_t k, int sign, bool leftward) {
  // Along +x the crossing adds s to the columns i < k: s to the start, -s from column k on. Along -x it adds -s to
  // the columns i >= k: -s to the start when k <= 0, else -s from column k on. Events subtract their sign.
  if (leftward) {
    if (k >= m_n) return;  // counts for no column
    touch(j);
    if (k <= 0) m_start[j] -= sign;
    else m_events[j].push_back({static_cast<int>(k), sign});
    return;
  }
  if (k <= 0) return;
  touch(j);
  m_start[j] += sign;
  if (k < m_n) m_events[j].push_back({static_cast<int>(k), sign});
}

void EdgeWinding::addBeyondGuard(int64_t y0, int64_t y1, int multiplicity, bool leftward) {
  if (y0 == y1 || multiplicity == 0) return;
  int j0, j1;
  rowsCrossed(y0, y1, j0, j1);
  const int sign = y1 > y0 ? multiplicity : -multiplicity;
  for (int j = j0; j < j1; ++j) addCrossing(j, leftward ? 0 : m_n, sign, leftward);
}

void EdgeWinding::addSegment(const FixedPoint& a, const FixedPoint& b, int multiplicity, bool leftward) {
  if (a.y == b.y || multiplicity == 0) return;
  int j0, j1;
  rowsCrossed(a.y, b.y, j0, j1);
  if (j0 >= j1) return;
  const int sign = b.y > a.y ? multiplicity : -multiplicity;
  // The edge lies right of centre (i 2^S + 2^(S-1), cy) iff its crossing x at height cy exceeds that centre's x:
  // i D < C(cy) with D = |dy| 2^S and C = |dy| (a.x - 2^(S-1)) + sgn(dy) dx (cy - a.y); it counts for i < ceil(C / D).
  const int64_t dx = b.x - a.x, dy = b.y - a.y;
  const int64_t ady = dy > 0 ? dy : -dy, sdx = dy > 0 ? dx : -dx;
  const int64_t D = ady * kSubpixelOne;
  int64_t C = ady * (a.x - kSubpixelHalf) + sdx * (int64_t(j0) * kSubpixelOne + kSubpixelHalf - a.y);
  const int64_t step = sdx * kSubpixelOne;
  for (int j = j0; j < j1; ++j, C += step) addCrossing(j, ceilDiv(C, D), sign, leftward);
}

}  // namespace ct
