// The colour cone buffer of glossy reflections (paper §5): the cone's-eye view of a reflection cone with, per
// pixel, the nearest surface and its depth. The reflection cone tracer shades what it sees (estimators/
// cone_reflection.cpp); this file only rasterises, with the same clipping and watertight spans as the shadow
// buffer (cone_buffer.h) plus a depth test.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cone/clip.h"
#include "cone/cone.h"
#include "cone/cone_view.h"
#include "cone/raster.h"
#include "core/math.h"

namespace ct {

/// What a buffer pixel sees (besides the background).
struct SurfaceItem {
  static constexpr uint32_t kLightBit = 0x80000000u;
  uint32_t object = 0;  ///< the shape's index (makeShapes order), or kLightBit + the light's index for an emitter
  uint32_t prim = 0;    ///< primitive within the shape (a mesh's triangle; 0 otherwise)
  static SurfaceItem ofLight(uint32_t light) { return {kLightBit | light, 0}; }
  bool isLight() const { return object >= kLightBit; }
  uint32_t lightIndex() const { return object - kLightBit; }
};

/// N x N surface-id + depth buffer of one cone. One instance per thread and recursion level; reset() allocates
/// nothing once the item list has reached its largest size.
///
/// Pixels are point-sampled at their centres (ConeView's convention: j = 0 is the bottom row) and only pixels
/// whose centre lies in the cone's disc X^2 + Y^2 <= 1/4 are drawn. Depth is the cone-local z (distance along
/// the axis) of the hit along the pixel-centre direction; a draw writes a pixel when its depth lies in
/// [zNear, zFar] and is strictly smaller than the stored one (the earlier draw wins ties), so the result does
/// not depend on drawing order except for exact ties.
class SurfaceBuffer {
 public:
  static constexpr uint32_t kBackground = 0xffffffffu;
  static constexpr int kMinResolution = 4;
  static constexpr int kMaxResolution = 256;

  /// N in [4, 256] (clamped). Allocates once.
  explicit SurfaceBuffer(int resolution = 64);

  int resolution() const { return m_n; }
  /// New cone (spread > 0): view and clip volume set up, every pixel set to the background at depth +inf.
  void reset(const Cone& cone);

  /// Triangle (world space, either winding): clipped in 3D against the near/far planes and a guard band,
  /// covered pixels from TriangleSpans (top-left rule, so triangles sharing an edge never both claim a pixel
  /// centre on it), depth per pixel exactly from the triangle's plane (1/z is affine in the image: the same as
  /// interpolating 1/z by barycentrics, without the snapping error). True when it won at least one pixel.
  bool drawTriangle(const Vec3& a, const Vec3& b, const Vec3& c, const SurfaceItem& item);
  /// Sphere: per row the pixel centres inside the projected conic, per pixel the nearer root of the ray–sphere
  /// quadratic that lies in [zNear, zFar] (the far root when the near one is in front of the near plane, e.g.
  /// the apex inside the sphere). True when it won at least one pixel.
  bool drawSphere(const Vec3& center, float radius, const SurfaceItem& item);
  /// Emitting sphere, drawn after every surface: pixels well inside its outline as drawSphere; pixels the outline
  /// crosses keep what is behind and record the light's share of the pixel in partials(): the area fraction from a
  /// linear ramp of the conic's signed distance (in pixels) across the pixel, as the reflection tracer's horizon
  /// (point-sampling the outline errs by up to half a pixel all round: the main error of small lights). Such a
  /// pixel's depth test uses the point of the pixel's ray nearest the centre when the ray misses. Falls back to
  /// drawSphere when the apex is inside. True when it won or partly covered a pixel.
  bool drawLight(const Vec3& center, float radius, const SurfaceItem& item);
  /// A pixel the outline of a light crosses: index j N + i, the light's share in (0, 1) and its item.
  struct Partial {
    uint32_t pixel;
    float share;
    uint32_t item;
  };
  const std::vector<Partial>& partials() const { return m_partials; }

  /// Infinite plane (either normal orientation): depth s / (-n.w) per pixel. True when it won a pixel.
  bool drawPlane(const Vec3& point, const Vec3& unitNormal, const SurfaceItem& item);

  /// Item index seen by pixel (i, j) (kBackground for none) and its depth (+inf for the background).
  uint32_t itemAt(int i, int j) const { return m_ids[size_t(j) * m_n + i]; }
  /// The item indices of row j (N entries).
  const uint32_t* itemRow(int j) const { return m_ids.data() + size_t(j) * m_n; }
  float depthAt(int i, int j) const { return m_depth[size_t(j) * m_n + i]; }
  const SurfaceItem& item(uint32_t id) const { return m_items[id]; }
  size_t itemCount() const { return m_items.size(); }
  /// Pixels of row j inside the disc: the span [discBegin(j), discEnd(j)).
  int discBegin(int j) const { return m_discLo[j]; }
  int discEnd(int j) const { return m_discHi[j]; }
  int discPixels() const { return m_discPixels; }
  /// A span of row j holding every pixel of the row that shows an item: [coveredBegin(j), coveredEnd(j)), empty
  /// (begin >= end) when the row shows only the background; it may include background pixels.
  int coveredBegin(int j) const { return m_rowLo[j]; }
  int coveredEnd(int j) const { return m_rowHi[j]; }
  const ConeView& view() const { return m_view; }
  /// World position of what pixel (i, j) sees (apex + depth * (2hX, 2hY, 1) in cone-local coordinates).
  Vec3 pointAt(int i, int j) const {
    const Vec3d w = m_view.pixelDirection(i, j);
    return m_view.toWorld(w * double(depthAt(i, j)));
  }
  /// Number of pixels showing a non-background item.
  int coveredPixels() const;

 private:
  bool write(int i, int j, double z, uint32_t id);
  uint32_t push(const SurfaceItem& item);
  bool finish(bool won);
  /// Row j's span [i0, i1) had a winning write: widen its covered span.
  void cover(int j, int i0, int i1) {
    m_rowLo[j] = std::min(m_rowLo[j], i0);
    m_rowHi[j] = std::max(m_rowHi[j], i1);
  }
  /// drawLight's rows: per row the span of the outline ellipse (centre m in the cone's frame, k = |m|^2 - r^2, its
  /// quadratic's alpha and A) widened by 2 pixels, into m_spanLo / m_spanHi (empty where the row's centre line
  /// misses it: drawLight takes the union with both neighbours').
  void lightRowSpans(const Vec3d& m, double k, double alpha, double A);

  int m_n = 0, m_discPixels = 0;
  ConeView m_view;
  ConeClipVolume m_clip;
  double m_pixelScale = 1;
  std::vector<float> m_depth;
  std::vector<uint32_t> m_ids;
  std::vector<SurfaceItem> m_items;
  std::vector<Partial> m_partials;
  std::vector<int> m_spanLo, m_spanHi;  ///< drawLight's per-row spans
  std::vector<int> m_discLo, m_discHi;
  std::vector<int> m_rowLo, m_rowHi;  ///< covered span per row
};

/// The disc pixels of an N x N view grouped by their distance to the centre, on which alone a rotationally
/// symmetric lobe's weight depends: a table costs one exp per distinct distance (N = 16: 30 instead of 200 pow
/// calls). Built once per resolution and thread (fill() uses a working array); fill() allocates nothing.
class PhongLobeLayout {
 public:
  /// N in [4, 256] (clamped as SurfaceBuffer does).
  explicit PhongLobeLayout(int resolution);
  int resolution() const { return m_n; }
  /// phongLobeWeights(resolution(), spread, exponent, out), the same weights up to float rounding.
  double fill(double spread, double exponent, float* out);

 private:
  int m_n = 0;
  std::vector<uint32_t> m_r2;       ///< per class: a^2 + b^2, (a, b) the pixel centre in half pixels from the centre
  std::vector<uint32_t> m_count;    ///< per class: its pixels
  std::vector<int32_t> m_classOf;   ///< per pixel (row-major): its class, -1 outside the disc
  std::vector<double> m_w;          ///< per class weight (fill's working array)
};

/// Phong-lobe weights of the disc pixels of an N x N view of spread h about the lobe axis (= the cone axis):
/// w_ij = dOmega_ij (e+1)/(2 pi) cos^e(angle to the axis), 0 outside the disc, then scaled so that they sum to
/// exactly the lobe's mass inside the half-angle atan(h), 1 - cos^(e+1) (the point-sampled solid angles alone
/// sum to it within the buffer's discretisation error). `out` gets N*N floats, row-major (index j*N + i).
/// Returns the mass.
double phongLobeWeights(int resolution, double spread, double exponent, float* out);

}  // namespace ct
