#include "cone/cone_debug.h"

#include "cone/clip.h"

namespace ct {

Image shadowBufferImage(const ConeBuffer& buffer, int magnify) {
  const int n = buffer.resolution();
  const int m = std::max(1, magnify);
  Image img(n * m, n * m);
  const Color lit(1.0f, 0.9f, 0.65f), covered(0.03f, 0.06f, 0.25f), outside(0.02f);
  for (int j = 0; j < n; ++j) {
    const int row = n - 1 - j;  // buffer row 0 is the bottom
    for (int i = 0; i < n; ++i) {
      const bool inDisc = i >= buffer.discBegin(j) && i < buffer.discEnd(j);
      const Color c = !inDisc ? outside : (buffer.isCovered(i, j) ? covered : lit);
      for (int y = 0; y < m; ++y)
        for (int x = 0; x < m; ++x) {
          const bool grid = m >= 4 && (x == 0 || y == 0);
          img.at(i * m + x, row * m + y) = grid ? c * 0.6f : c;
        }
    }
  }
  return img;
}

void drawViewSegment(Image& image, const ConeView& view, int magnify, const Vec3& a, const Vec3& b, const Color& colour) {
  Vec3d p = view.toLocal(a), q = view.toLocal(b);
  const double zn = view.zNear();
  if (p.z < zn && q.z < zn) return;
  if (p.z < zn || q.z < zn) {  // keep the part in front of the near plane
    Vec3d& out = p.z < zn ? p : q;
    const Vec3d& in = p.z < zn ? q : p;
    out = clipPoint(in, out, in.z - zn, out.z - zn);
  }
  // Image coordinates: column (X + 0.5) N m, row (0.5 - Y) N m (row 0 is the top).
  const double scale = double(view.resolution()) * std::max(1, magnify);
  const double x0 = (view.projectX(p) + 0.5) * scale, y0 = (0.5 - view.projectY(p)) * scale;
  const double x1 = (view.projectX(q) + 0.5) * scale, y1 = (0.5 - view.projectY(q)) * scale;
  const double len = std::max(std::fabs(x1 - x0), std::fabs(y1 - y0));
  const int steps = static_cast<int>(std::min(len, 4.0 * scale)) + 1;
  for (int k = 0; k <= steps; ++k) {
    const double t = double(k) / steps;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    if (x >= 0 && y >= 0 && x < image.width && y < image.height) image.at(int(x), int(y)) = colour;
  }
}

}  // namespace ct
