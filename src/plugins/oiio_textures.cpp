// The OpenImageIO texture backend (materials/texture_backend.h), built as the plugin conetrace_oiio: lookups go
// through OpenImageIO's TextureSystem (MIP maps built on first use, anisotropic filtering over the caller's
// footprint); texels are converted to linear RGB before they are filtered, so a filtered texture converges to the
// mean of its linear texels.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <atomic>
#include <stdexcept>

#include <fmt/format.h>

#include "materials/texture_backend.h"

namespace ct {
namespace {

using OIIO::Filesystem::IOMemReader;

/// The name OpenImageIO opens a source by: its file, or for embedded bytes a name whose extension picks the decoder.
/// `instance` keeps the embedded images of different samplers apart in the process-wide cache.
std::string decoderName(const TextureSource& t, uint64_t instance, size_t index) {
  return t.bytes ? fmt::format("embedded-texture-{}-{}.{}", instance, index, t.format) : t.path;
}

/// A configuration that makes ImageInput::open read from `proxy` (when not null) instead of the file.
OIIO::ImageSpec proxyConfig(OIIO::Filesystem::IOProxy* proxy) {
  OIIO::ImageSpec config;
  if (proxy) {
    void* p = proxy;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &p);
  }
  return config;
}

/// Integer images (PNG, JPEG, ...) are sRGB-encoded unless the file says it is linear; float images (EXR, HDR) are
/// linear.
bool isSrgbEncoded(const OIIO::ImageSpec& spec) {
  if (spec.format.is_floating_point()) return false;
  const std::string cs = OIIO::Strutil::lower(spec.get_string_attribute("oiio:ColorSpace"));
  return cs != "linear" && cs != "scene_linear";
}

/// What the ImageCache reads instead of the file: the image decoded whole at open, as 3-channel linear float (grey
/// repeated, alpha dropped), so that OpenImageIO's MIP maps and filters average linear radiometric values. Reads
/// from the "oiio:ioproxy" of its configuration when one is given (embedded images).
class LinearRgbInput final : public OIIO::ImageInput {
 public:
  const char* format_name() const override { return "conetrace-linear-rgb"; }
  bool open(const std::string& name, OIIO::ImageSpec& newspec) override { return open(name, newspec, {}); }
  bool open(const std::string& name, OIIO::ImageSpec& newspec, const OIIO::ImageSpec& config) override {
    OIIO::Filesystem::IOProxy* proxy = nullptr;
    if (const OIIO::ParamValue* p = config.find_attribute("oiio:ioproxy", OIIO::TypeDesc::PTR)) {
      proxy = *static_cast<OIIO::Filesystem::IOProxy* const*>(p->data());
      proxy->seek(0);
    }
    const OIIO::ImageSpec innerConfig = proxyConfig(proxy);
    auto in = OIIO::ImageInput::open(name, &innerConfig, proxy);
    if (!in) {
      errorfmt("{}", OIIO::geterror());
      return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    const int w = spec.width, h = spec.height, nc = spec.nchannels;
    std::vector<float> raw(size_t(w) * h * nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, raw.data())) {
      errorfmt("{}", in->geterror());
      return false;
    }
    const bool srgb = isSrgbEncoded(spec);
    m_pixels.resize(size_t(w) * h * 3);
    for (size_t i = 0; i < size_t(w) * h; ++i)
      for (int c = 0; c < 3; ++c) {
        const float v = raw[i * nc + (nc >= 3 ? c : 0)];
        m_pixels[i * 3 + c] = srgb ? srgbToLinear(v) : v;
      }
    m_spec = OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT);
    newspec = m_spec;
    return true;
  }
  bool close() override { return true; }
  bool read_native_scanline(int subimage, int miplevel, int y, int /*z: 2-D images only*/, void* data) override {
    if (subimage != 0 || miplevel != 0 || y < 0 || y >= m_spec.height) return false;
    const size_t row = size_t(m_spec.width) * 3;
    std::copy_n(m_pixels.data() + size_t(y) * row, row, static_cast<float*>(data));
    return true;
  }

 private:
  std::vector<float> m_pixels;
};

OIIO::ImageInput* createLinearRgbInput() { return new LinearRgbInput; }


class OiioSampler final : public TextureSampler {
 public:
  explicit OiioSampler(const std::vector<TextureSource>& textures) {
    // The process-wide system: OpenImageIO 2.4's TextureSystem::destroy of a private one deletes it through the
    // wrong type (an AddressSanitizer new-delete-type-mismatch inside the library), so none is ever destroyed.
    // Each sampler's files are invalidated when it ends, so the next render reads them afresh.
    static std::atomic<uint64_t> instances{0};
    const uint64_t instance = instances++;
    m_system = OIIO::TextureSystem::create(true);
    OIIO::ImageCache* cache = m_system->imagecache();
    cache->attribute("automip", 1);  // untiled images get their MIP levels built in memory
    m_system->attribute("gray_to_rgb", 1);
    for (size_t i = 0; i < textures.size(); ++i) {
      const TextureSource& t = textures[i];
      IOMemReader* proxy = nullptr;
      if (t.bytes) proxy = m_proxies.emplace_back(std::make_unique<IOMemReader>(t.bytes->data(), t.bytes->size())).get();
      const OIIO::ImageSpec config = proxyConfig(proxy);
      const OIIO::ustring name(decoderName(t, instance, i));
      cache->add_file(name, &createLinearRgbInput, &config);
      m_names.push_back(name);
      m_handles.push_back(m_system->get_texture_handle(name));
    }
  }
  ~OiioSampler() override {
    for (const OIIO::ustring& name : m_names) m_system->imagecache()->invalidate(name, true);
  }

  Color lookup(uint32_t index, const TextureFootprint& f) const override {
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;  // interpolating: a texel's centre gives the texel
    float rgb[3] = {0, 0, 0};
    if (!m_system->texture(m_handles[index], m_system->get_perthread_info(), opt, f.st.x, f.st.y, f.dx.x, f.dx.y,
                           f.dy.x, f.dy.y, 3, rgb))
      throw std::runtime_error(fmt::format("texture lookup failed: {}", m_system->geterror()));
    return {rgb[0], rgb[1], rgb[2]};
  }

 private:
  OIIO::TextureSystem* m_system = nullptr;
  std::vector<std::unique_ptr<IOMemReader>> m_proxies;  // embedded images, read by their LinearRgbInput
  std::vector<OIIO::ustring> m_names;
  std::vector<OIIO::TextureSystem::TextureHandle*> m_handles;
};

class OiioBackend final : public TextureBackend {
 public:
  std::string imageProblem(const TextureSource& t, int maxSide) const override {
    std::unique_ptr<IOMemReader> proxy;
    if (t.bytes) proxy = std::make_unique<IOMemReader>(t.bytes->data(), t.bytes->size());
    const OIIO::ImageSpec config = proxyConfig(proxy.get());
    auto in = OIIO::ImageInput::open(decoderName(t, 0, 0), &config, proxy.get());
    if (!in) {
      const std::string why = OIIO::geterror();
      return fmt::format("is not a readable image{}", why.empty() ? "" : ": " + why);
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return "is an empty image";
    if (spec.width > maxSide || spec.height > maxSide)
      return fmt::format("is {}x{} texels, more than the limit of {} on a side", spec.width, spec.height, maxSide);
    return {};
  }
  std::unique_ptr<TextureSampler> open(const std::vector<TextureSource>& textures) const override {
    return std::make_unique<OiioSampler>(textures);
  }
};

}  // namespace
}  // namespace ct

extern "C" ct::TextureBackend* conetraceTextureBackend() {
  static ct::OiioBackend backend;
  return &backend;
}
