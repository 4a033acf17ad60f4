#include "materials/texture.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <stdexcept>

#include <fmt/format.h>

#include "io/image_io.h"
#include "io/input_file.h"

namespace ct {
namespace {

using OIIO::Filesystem::IOMemReader;

/// The name OpenImageIO opens a source by: its file, or for embedded bytes a name whose extension picks the decoder.
std::string decoderName(const TextureSource& t, size_t index) {
  return t.bytes ? fmt::format("embedded-texture-{}.{}", index, t.format) : t.path;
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

}  // namespace

std::string textureProblem(const TextureSource& t) {
  if (!t.bytes)
    if (std::string why = inputFileProblem(t.path, kMaxMeshFileBytes); !why.empty()) return why;
  std::unique_ptr<IOMemReader> proxy;
  if (t.bytes) proxy = std::make_unique<IOMemReader>(t.bytes->data(), t.bytes->size());
  const OIIO::ImageSpec config = proxyConfig(proxy.get());
  auto in = OIIO::ImageInput::open(decoderName(t, 0), &config, proxy.get());
  if (!in) {
    const std::string why = OIIO::geterror();
    return fmt::format("is not a readable image{}", why.empty() ? "" : ": " + why);
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return "is an empty image";
  if (spec.width > kMaxTextureSide || spec.height > kMaxTextureSide)
    return fmt::format("is {}x{} texels, more than the limit of {} on a side", spec.width, spec.height,
                       kMaxTextureSide);
  return {};
}

struct TextureLookup::Impl {
  OIIO::TextureSystem* system = nullptr;
  std::vector<std::unique_ptr<IOMemReader>> proxies;  // embedded images, read by their LinearRgbInput
  std::vector<OIIO::TextureSystem::TextureHandle*> handles;
};

TextureLookup::TextureLookup(const std::vector<TextureSource>& textures) : m_impl(std::make_unique<Impl>()) {
  Impl& m = *m_impl;
  m.system = OIIO::TextureSystem::create(false);  // private: its own ImageCache
  OIIO::ImageCache* cache = m.system->imagecache();
  cache->attribute("automip", 1);  // untiled images get their MIP levels built in memory
  m.system->attribute("gray_to_rgb", 1);
  for (size_t i = 0; i < textures.size(); ++i) {
    const TextureSource& t = textures[i];
    IOMemReader* proxy = nullptr;
    if (t.bytes) proxy = m.proxies.emplace_back(std::make_unique<IOMemReader>(t.bytes->data(), t.bytes->size())).get();
    const OIIO::ImageSpec config = proxyConfig(proxy);
    const OIIO::ustring name(decoderName(t, i));
    cache->add_file(name, &createLinearRgbInput, &config);
    m.handles.push_back(m.system->get_texture_handle(name));
  }
}

TextureLookup::~TextureLookup() { OIIO::TextureSystem::destroy(m_impl->system, true); }

Color TextureLookup::lookup(uint32_t index, const TextureFootprint& f) const {
  Impl& m = *m_impl;
  OIIO::TextureOpt opt;
  opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
  opt.interpmode = OIIO::TextureOpt::InterpBilinear;  // interpolating: a texel's centre gives the texel
  float rgb[3] = {0, 0, 0};
  if (!m.system->texture(m.handles[index], m.system->get_perthread_info(), opt, f.st.x, f.st.y, f.dx.x, f.dx.y, f.dy.x,
                         f.dy.y, 3, rgb))
    throw std::runtime_error(fmt::format("texture lookup failed: {}", m.system->geterror()));
  return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace ct
