// Image textures: validation when a scene is loaded, and filtered lookups when it renders. Both go through the
// texture backend (materials/texture_backend.h: OpenImageIO's TextureSystem, MIP maps built on first use,
// anisotropic filtering over the footprint given by the caller, texels converted to linear RGB before they are
// filtered), a plugin loaded the first time a texture is checked.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "materials/texture_backend.h"

namespace ct {

/// Largest side of a texture image, in texels.
inline constexpr int kMaxTextureSide = 16384;

/// Why `texture` cannot be used as an image texture, or "" when it can: a missing or unreadable file, bytes that no
/// image reader recognises, an empty image or one larger than kMaxTextureSide, or the texture plugin missing.
/// Never throws.
std::string textureProblem(const TextureSource& texture);

/// Filtered lookups of a scene's textures. One per render; lookups are thread-safe.
class TextureLookup {
 public:
  /// Registers every texture of the list (embedded images are read from their bytes). The sources must have passed
  /// textureProblem; they must outlive this object. Throws std::runtime_error when the texture plugin is missing.
  explicit TextureLookup(const std::vector<TextureSource>& textures);
  ~TextureLookup();
  TextureLookup(const TextureLookup&) = delete;
  TextureLookup& operator=(const TextureLookup&) = delete;

  /// Linear RGB of texture `index` averaged over footprint `f`, repeating periodically outside [0, 1]^2 (s runs
  /// left to right, t top to bottom of the image). Grey images give grey, alpha is ignored.
  Color lookup(uint32_t index, const TextureFootprint& f) const;

 private:
  std::unique_ptr<TextureSampler> m_sampler;
};

}  // namespace ct
