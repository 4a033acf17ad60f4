// The interface between the renderer and its image-texture backend. The backend (OpenImageIO, src/plugins/) lives
// in a plugin that texture.cpp loads on first use, so a process that never reads a texture never loads OpenImageIO
// and the ~250 shared libraries it depends on.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/math.h"
#include "scene/scene.h"

namespace ct {

/// A texture's footprint in texture coordinates: the parallelogram spanned by two (ds, dt) offsets around (s, t),
/// each the change of (s, t) over one sample spacing (OpenImageIO's dsdx, dtdx / dsdy, dtdy). Zero offsets ask for
/// an unfiltered (bilinearly interpolated) texel.
struct TextureFootprint {
  Vec2 st;
  Vec2 dx, dy;
};

/// Filtered lookups of one list of textures; thread-safe.
class TextureSampler {
 public:
  virtual ~TextureSampler() = default;
  /// Linear RGB of texture `index` averaged over `f`, repeating periodically outside [0, 1]^2.
  virtual Color lookup(uint32_t index, const TextureFootprint& f) const = 0;
};

class TextureBackend {
 public:
  virtual ~TextureBackend() = default;
  /// Why the image of `texture` cannot be used ("" when it can): bytes no decoder recognises, an empty image, one
  /// larger than `maxSide` texels on a side. The file itself has already been checked to be a readable regular file.
  virtual std::string imageProblem(const TextureSource& texture, int maxSide) const = 0;
  /// A sampler of `textures`, which must have passed imageProblem and outlive it.
  virtual std::unique_ptr<TextureSampler> open(const std::vector<TextureSource>& textures) const = 0;
};

}  // namespace ct

/// The plugin's one entry point: its backend, alive for the rest of the process.
extern "C" ct::TextureBackend* conetraceTextureBackend();
inline constexpr const char* kTextureBackendEntry = "conetraceTextureBackend";
