// The shadow cone buffer (paper §4): a small scan-line renderer in the cone's-eye view whose
// solid-angle-weighted covered fraction is the blocked fraction of a sphere light.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cone/clip.h"
#include "cone/cone.h"
#include "cone/cone_view.h"
#include "cone/edge_winding.h"
#include "cone/raster.h"
#include "core/math.h"

namespace ct {

/// Coverage buffer of one cone. One instance per thread, reused for every cone (reset allocates nothing).
///
/// Pixels are point-sampled at their centres; a pixel belongs to the light when its centre lies in the
/// disc of radius 0.5 (see ConeView). Coverage is one bit per pixel, ceil(N/64) 64-bit words per row;
/// every draw ORs spans into it, clamped to the light's disc, so drawing order never matters.
/// blockedFraction() weighs covered pixels by their solid angle: exactly 0 when nothing is covered and
/// exactly 1 when every light pixel is.
class ConeBuffer {
 public:
  static constexpr int kMinResolution = 4;
  static constexpr int kMaxResolution = 256;
  /// Degree of the per-cone polynomial that approximates the solid-angle weight (see blockedFraction).
  static constexpr int kWeightDegree = 5;
  /// Cones wider than this spread (h = tan(half-angle) > 1, i.e. > 45 deg) sum exact per-pixel weights.
  static constexpr double kPolynomialMaxSpread = 1.0;
  /// Guard band of the triangle clipper, in pixels outside the buffer on every side.
  static constexpr double kGuardPixels = 1.0;

  /// N x N buffer, N in [4, 256] (clamped). Allocates once.
  explicit ConeBuffer(int resolution = 64);

  int resolution() const { return m_n; }

  /// New cone (spread > 0, tMax > tMin): view set up, coverage cleared; no allocation.
  void reset(const Cone& cone);

  /// Draws a triangle (world space, either winding). Clipped in 3D against the near plane
  /// z = zNear, the far plane (z = tMax or the cone's oblique one) and a guard band, then scan-converted watertight (top-left rule).
  /// Returns true when it covered at least one new light pixel.
  bool drawTriangle(const Vec3& a, const Vec3& b, const Vec3& c);
  /// Draws a sphere by its exact projected outline (a conic, solved per row). If the apex lies inside
  /// the sphere, the directions whose exit from it lies within [zNear, tMax] are covered. Spheres wholly nearer than zNear or farther than tMax draw
  /// nothing (as do spheres wholly beyond an oblique far plane); of a sphere straddling the far plane the directions
  /// whose entry lies before that plane are covered (per row, quadratics in X). Returns true on new coverage.
  bool drawSphere(const Vec3& center, float radius);
  /// Draws the infinite plane through `point` with unit normal `unitNormal` (either orientation): the
  /// directions whose hit depth lies in [zNear, tMax] and whose hit lies before an oblique far plane (if any), a strip
  /// between two parallel lines of the view cut by a third line.
  /// A plane through the apex covers nothing (it projects to a line). Returns true on new coverage.
  bool drawPlane(const Vec3& point, const Vec3& unitNormal);

  /// Silhouette edges: adds the edge a -> b, counted `multiplicity` times, to the pending winding
  /// numbers (EdgeWinding). The caller guarantees that both endpoints lie within the depth range [zNear, tMax]
  /// (edges of triangles wholly inside it; others are ignored). The edge is clipped against the guard band's side
  /// planes exactly as drawTriangle clips the triangles sharing it. With `leftward` the winding is counted along -x
  /// (see EdgeWinding), else along +x; a part beyond that side's guard (the counted side) crosses rows to the
  /// counted side of every pixel centre, and counts as the guard segment from where the edge crosses the guard to
  /// a fixed height: beyond the buffer on the side of the escape plane (the top guard plane when `viaTop`, else the
  /// bottom one) when its vertex lies beyond that plane, else beyond the buffer's other side. For the closed
  /// outlines that whole sets of triangles have (the sum of their edges) the fixed heights telescope away, so adding
  /// the edges of a set of triangles and filling covers exactly the pixels drawTriangle covers, whichever way they
  /// are counted, and an edge added in both directions cancels. Returns false when the edge cannot count
  /// (multiplicity 0, not finite, an endpoint outside the depth range, both endpoints beyond the top, the bottom or
  /// the uncounted side plane, or both beyond the counted one on the same side of the escape plane): whatever finds
  /// the edges, the ones drawn are then the same.
  bool addEdge(const Vec3& a, const Vec3& b, int multiplicity, bool leftward = false, bool viaTop = false);
  /// Covers every light pixel whose pending winding number is not zero (the non-zero rule), then forgets the
  /// edges. Returns true on new coverage.
  bool fillEdges();
  /// The light's outline as the mask: covers every light pixel of row j outside the closed interval
  /// [xlo, xhi] of normalised image X that `insideSpan(Y, xlo, xhi)` gives for the row's centre Y (false: the row
  /// has none), for lights whose outline is convex and smaller than the cone's disc. Returns true on new coverage.
  template <class InsideSpan>
  bool coverOutside(InsideSpan&& insideSpan) {
    bool changed = false;
    for (int j = 0; j < m_n; ++j) {
      double xlo = 1, xhi = 0;
      int i0 = m_n, i1 = m_n;
      if (insideSpan(m_view.pixelCenter(j), xlo, xhi)) spanOfInterval(xlo, xhi, m_n, i0, i1);
      if (i0 >= i1) i0 = i1 = m_n;
      changed |= orSpan(j, 0, i0);
      changed |= orSpan(j, i1, m_n);
    }
    return changed;
  }
  /// Side planes, near and far plane of the triangle clipper (for the silhouette search's box tests).
  const ConeClipVolume& clipVolume() const { return m_clip; }

  /// Reference paths for tests: the straightforward per-row versions (every row of the triangle's extent,
  /// one floorDiv per edge per row; blockedFraction without the per-row tables). They cover exactly the same
  /// pixels, return the same values, and blockedFractionReference agrees with blockedFraction to rounding.
  bool drawTriangleReference(const Vec3& a, const Vec3& b, const Vec3& c);
  double blockedFractionReference() const;

  /// Every light pixel is covered: nothing drawn later can change the result.
  bool isFull() const { return m_fullRows == m_n; }
  /// True when no pixel is covered.
  bool isEmpty() const { return !m_any; }
  /// Solid-angle weighted covered fraction of the light, in [0, 1].
  double blockedFraction() const;
  double visibleFraction() const { return 1.0 - blockedFraction(); }
  /// The same with exact per-pixel weights (slow; reference for tests, and the path for wide cones).
  double blockedFractionExact() const;
  /// Cosine-weighted visible share: sum over uncovered light pixels of dOmega * max(0, n.w) divided by the same
  /// sum over all light pixels, for the unit direction `nLocal` in the cone's frame (ConeView::dirToLocal of the
  /// shading normal). Times the unoccluded integral of max(0, n.w) over the cap it converges to the integral of
  /// V(w) max(0, n.w) dw itself, which a plain visible fraction does not (the cosine varies across a large light).
  /// Exactly 1 when nothing is covered, 0 when everything is or no light pixel faces n. Moments of a per-cone
  /// polynomial (as blockedFraction), clipped per row to the columns facing n; the exact per-pixel sum for cones
  /// wider than kPolynomialMaxSpread.
  double visibleCosineFraction(const Vec3d& nLocal) const;
  /// The same by the exact per-pixel sum: the reference for tests, and the path for wide cones.
  double visibleCosineFractionExact(const Vec3d& nLocal) const;
  /// Visible share weighted by a Phong lobe: the sum over uncovered light pixels above the plane of unit normal
  /// `ngLocal` of dOmega max(0, axis.w)^exponent, divided by the same sum over all light pixels above it (unit
  /// vectors in the cone's frame). Times the lobe's exact mass over the cap above the surface it converges to the
  /// visible mass, the factor of a highlight. Exactly 1 when nothing is covered; the unweighted visible fraction
  /// where no light pixel has lobe weight. Per pixel: for partly covered buffers only.
  double visibleLobeFraction(const Vec3d& axisLocal, double exponent, const Vec3d& ngLocal) const;
  /// Unweighted fraction coveredPixels / lightPixels.
  double coveredPixelFraction() const { return double(coveredPixels()) / double(m_lightPixels); }

  int coveredPixels() const;
  int lightPixels() const { return m_lightPixels; }
  /// Coverage of pixel (i, j): column i, row j, j = 0 is the bottom row (most negative local y, see ConeView).
  bool isCovered(int i, int j) const {
    return (m_bits[size_t(j) * m_words + (i >> 6)] >> (i & 63)) & 1u;
  }
  /// Light pixels of row j: the span [discBegin(j), discEnd(j)).
  int discBegin(int j) const { return m_discLo[j]; }
  int discEnd(int j) const { return m_discHi[j]; }
  const ConeView& view() const { return m_view; }

 private:
  /// Sums of a per-pixel weight over the light pixels: the covered ones, the others, and all.
  struct PixelSums {
    double covered = 0, uncovered = 0, total = 0;
  };
  /// weight(i, j, X', Y') summed over the light pixels row by row (X' = 2X, Y' = 2Y: the pixel centre's direction
  /// is (h X', h Y', 1)); the exact per-pixel sums behind the shares below.
  template <class Weight>
  PixelSums sumOverLightPixels(const Weight& weight) const;
  /// ORs the span [i0, i1) of row j (clamped to the light's disc); true when a bit changed.
  bool orSpan(int j, int i0, int i1);
  /// drawSphere for an apex inside the sphere (centre m in the cone's frame, radius r).
  bool drawEnclosingSphere(const Vec3d& m, double r);
  /// drawSphere's rows j0..j1 for an apex outside the sphere (k = |m|^2 - r^2 > 0); kCutAtFar when the sphere
  /// reaches beyond the far plane.
  template <bool kCutAtFar>
  bool drawSphereRows(const Vec3d& m, double k, int j0, int j1);
  bool drawFixedTriangle(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c);
  bool drawFixedTriangleReference(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c);
  bool drawTriangleImpl(const Vec3& a, const Vec3& b, const Vec3& c, bool reference);
  /// Cone-local point (z > 0) -> snapped pixel units, as every triangle vertex is snapped.
  FixedPoint project(const Vec3d& q) const {
    const double s = m_pixelScale / q.z, half = 0.5 * m_n;
    return snapToFixed(half + q.x * s, half + q.y * s);
  }
  /// Snapped height of q clamped to two pixels beyond the buffer (for where an edge crosses the counted guard).
  int64_t clampedHeight(const Vec3d& q) const {
    const double v = std::clamp(0.5 * m_n + q.y * (m_pixelScale / q.z), -kClampPixels, m_n + kClampPixels);
    return snapToFixed(0, v).y;
  }
  /// The heights to which addEdge moves the mesh vertices beyond the counted guard: clampedHeight's bounds.
  static int64_t belowGuardHeight() { return snapToFixed(0, -kClampPixels).y; }
  int64_t aboveGuardHeight() const { return snapToFixed(0, m_n + kClampPixels).y; }
  static constexpr double kClampPixels = 2.0;  ///< clampedHeight's reach beyond the buffer, in pixels
  /// True when row j has a light pixel in [i0, i1) (0 <= i0 < i1 <= N) that is not covered yet.
  bool rowNeeds(int j, int i0, int i1) const;
  /// Per-cone polynomial coefficients of the weight (see blockedFraction), computed on first use per cone.
  const std::array<double, kWeightDegree + 1>& weightCoefficients() const;
  /// S_k contribution of covered run sums q (per-row column sums of X'^(2m)) in row j.
  void addRowMoments(int j, const std::array<double, kWeightDegree + 1>& q, std::array<double, kWeightDegree + 1>& S) const;

  static constexpr int kTerms = kWeightDegree + 1;
  /// The constructor's stages, all depending on N alone (m_view set to a unit cone): the light pixels (per row one
  /// span of pixel centres inside the disc); the weight tables of blockedFraction and visibleCosineFraction (column
  /// prefix sums, row powers, disc and full-row moments); the inverse Vandermonde matrix of the Chebyshev nodes.
  void layOutDisc();
  void buildWeightTables();
  void invertChebyshevVandermonde();
  /// sum_k c_k S_k over sum_k c_k (disc moments): the covered share from the covered moments S, clamped to [0, 1].
  double coveredShare(const std::array<double, kTerms>& c, const std::array<double, kTerms>& S) const;
  int m_n = 0, m_words = 1;
  ConeView m_view;
  ConeClipVolume m_clip;
  EdgeWinding m_winding;  ///< pending silhouette edges
  std::vector<uint64_t> m_bits;      ///< coverage, m_words per row
  std::vector<uint64_t> m_discBits;  ///< light pixels, m_words per row
  std::vector<int> m_discLo, m_discHi;
  std::vector<uint8_t> m_rowFull;
  int m_fullRows = 0, m_lightPixels = 0;
  bool m_any = false;
  double m_pixelScale = 1;  ///< N / (2h): local x/z -> pixel units
  // Weights (see blockedFraction): prefix sums over columns of X'^(2m), X' = 2X, m = 0..kWeightDegree;
  // powers of Y'^2 per row; light-disc moments sum u'^k; inverse Vandermonde of the Chebyshev nodes.
  std::vector<double> m_prefix;      ///< (N + 1) * kTerms, [i * kTerms + m]
  std::vector<double> m_prefixOdd;   ///< the same for X'^(2m+1)
  std::vector<double> m_rowY2;       ///< Y'^2 per row
  std::array<double, kTerms> m_discMoments{};
  std::array<double, kTerms * kTerms> m_vinv{};
  std::array<double, kTerms> m_nodes{};
  std::vector<double> m_rowMoments;  ///< N * kTerms: S_k of row j when it is wholly covered
  std::vector<double> m_rowMomentsOdd;  ///< the same for the odd moments (visibleCosineFraction)
  mutable std::array<double, kTerms> m_coef{};
  mutable bool m_coefValid = false;
};

}  // namespace ct
