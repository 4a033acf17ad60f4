// Image textures: validation when a scene is loaded, and filtered lookups when it renders. The lookups go through
// OpenImageIO's TextureSystem (MIP maps built on first use, anisotropic filtering over the footprint given by the
// caller); texels are converted to linear RGB before they are filtered, so a filtered texture converges to the
// mean of its linear texels.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/math.h"
#include "scene/scene.h"

namespace ct {

/// Largest side of a texture image, in texels.
inline constexpr int kMaxTextureSide = 16384;

/// Why `texture` cannot be used as an image texture, or "" when it can: a missing or unreadable file, bytes that no
/// image reader recognises, an empty image or one larger than kMaxTextureSide. Never throws.
std::string textureProblem(const TextureSource& texture);

/// A texture's footprint in texture coordinates: the parallelogram spanned by two (ds, dt) offsets around (s, t),
/// each the change of (s, t) over one sample spacing (OpenImageIO's dsdx, dtdx / dsdy, dtdy). Zero offsets ask for
/// an unfiltered (bilinearly interpolated) texel.
struct TextureFootprint {
  Vec2 st;
  Vec2 dx, dy;
};

/// Filtered lookups of a scene's textures. One per render; lookups are thread-safe.
class TextureLookup {
 public:
  /// Registers every texture of the list (embedded images are read from their bytes). The sources must have passed
  /// textureProblem; they must outlive this object.
  explicit TextureLookup(const std::vector<TextureSource>& textures);
  ~TextureLookup();
  TextureLookup(const TextureLookup&) = delete;
  TextureLookup& operator=(const TextureLookup&) = delete;

  /// Linear RGB of texture `index` averaged over footprint `f`, repeating periodically outside [0, 1]^2 (s runs
  /// left to right, t top to bottom of the image). Grey images give grey, alpha is ignored.
  Color lookup(uint32_t index, const TextureFootprint& f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace ct
