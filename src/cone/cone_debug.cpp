#include "cone/cone_debug.h"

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

}  // namespace ct
