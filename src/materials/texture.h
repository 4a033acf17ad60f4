// Image textures: validation when a scene is loaded, and filtered lookups when it renders. Both go through the
// texture backend (materials/texture_backend.h: OpenImageIO's TextureSystem, MIP maps built on first use,
// anisotropic filtering over the footprint given by the caller, texels converted to linear RGB before they are
// filtered), a plugin loaded the first time a texture is checked.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "materials/texture_backend.h"

namespace ct {

/// Largest side of a texture image, in texels.
inline constexpr int kMaxTextureSide = 16384;

/// The environment variable that names the texture plugin's file, replacing the search below (packagers, tests).
inline constexpr const char* kTexturePluginEnv = "CONETRACE_TEXTURE_PLUGIN";

/// What the texture plugin's search starts from (texture.cpp fills it for this process).
struct TexturePluginLocations {
  std::string override;              ///< kTexturePluginEnv's value, or empty
  std::filesystem::path binaryDir;   ///< folder of the binary holding the library (empty when unknown)
  std::string relative;              ///< the installed plugin relative to bindir ("../lib/conetrace/conetrace_oiio.so")
  std::string buildPath;             ///< the plugin in the build folder
  std::string installPath;           ///< the plugin in the configured install folder
};

/// Where the plugin is looked for, in order; the first that loads is used. With an override, that file alone;
/// otherwise beside the binary as installed (binaryDir / relative, skipped when binaryDir is empty, so an installed
/// tree that was moved still finds its own plugin first), the build folder's, the install folder's.
std::vector<std::filesystem::path> texturePluginSearchPath(const TexturePluginLocations& where);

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
