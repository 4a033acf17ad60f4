// PNG via stb_image / stb_image_write (implementation lives in libstb), EXR via OpenEXR's scan-line API.
#include "io/image_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include "core/file_extension.h"
#include "io/atomic_file.h"

namespace ct {

namespace {

enum class Format { Png, Exr, Unknown };

Format formatOf(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return Format::Png;
  if (ext == ".exr") return Format::Exr;
  return Format::Unknown;
}

std::string unsupportedMessage(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return "unsupported image extension '" + (ext.empty() ? std::string("(none)") : ext) + "' of '" + path +
         "' (choices: .png, .exr)";
}

/// Linear value -> 8-bit sRGB code: clamp to [0, 1] (NaN -> 0), transfer curve, round to nearest.
std::uint8_t encodeSrgb8(float v) {
  const float c = v > 0 ? (v < 1 ? v : 1.0f) : 0.0f;  // also maps NaN to 0
  return static_cast<std::uint8_t>(std::lround(linearToSrgb(c) * 255.0f));
}

/// An OpenEXR output stream into memory, so the file itself is written (and checked) by OutputFiles.
class MemoryOStream : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    if (m_pos + static_cast<size_t>(n) > m_bytes.size()) m_bytes.resize(m_pos + static_cast<size_t>(n));
    std::memcpy(m_bytes.data() + m_pos, c, static_cast<size_t>(n));
    m_pos += static_cast<size_t>(n);
  }
  uint64_t tellp() override { return m_pos; }
  void seekp(uint64_t pos) override { m_pos = static_cast<size_t>(pos); }
  std::string take() { return std::move(m_bytes); }

 private:
  std::string m_bytes;
  size_t m_pos = 0;
};

std::string encodePng(const std::string& path, const Image& img) {
  std::vector<std::uint8_t> bytes(img.pixels.size() * 3);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    bytes[3 * i + 0] = encodeSrgb8(img.pixels[i].r);
    bytes[3 * i + 1] = encodeSrgb8(img.pixels[i].g);
    bytes[3 * i + 2] = encodeSrgb8(img.pixels[i].b);
  }
  std::string png;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
  };
  if (stbi_write_png_to_func(append, &png, img.width, img.height, 3, bytes.data(), img.width * 3) == 0)
    throw std::runtime_error("cannot write image '" + path + "': PNG encoder failed");
  return png;
}

std::string encodeExr(const std::string& path, const Image& img) {
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    // Colour is three packed floats: one interleaved buffer, strides of one pixel and one row.
    const std::size_t xs = sizeof(Color), ys = sizeof(Color) * static_cast<std::size_t>(img.width);
    char* base = const_cast<char*>(reinterpret_cast<const char*>(img.pixels.data()));
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base + offsetof(Color, r), xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + offsetof(Color, g), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + offsetof(Color, b), xs, ys));
    MemoryOStream stream;
    {
      Imf::OutputFile file(stream, header);
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    }  // the destructor writes the line offset table
    return stream.take();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write image '" + path + "': " + e.what());
  }
}

Image readPng(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> guard(f, &std::fclose);
  std::array<unsigned char, 8> sig{};
  static constexpr std::array<unsigned char, 8> kPngSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::fread(sig.data(), 1, sig.size(), f) != sig.size() || sig != kPngSignature)
    throw std::runtime_error("not a PNG file (bad signature)");
  std::rewind(f);

  int w = 0, h = 0, channelsInFile = 0;
  const bool sixteen = stbi_is_16_bit_from_file(f) != 0;
  std::rewind(f);
  Image img;
  if (sixteen) {
    std::unique_ptr<stbi_us, void (*)(void*)> data(stbi_load_from_file_16(f, &w, &h, &channelsInFile, 3),
                                                  &stbi_image_free);
    if (!data) throw std::runtime_error(std::string("PNG decoder: ") + stbi_failure_reason());
    img = Image(w, h);
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
      const stbi_us* p = data.get() + 3 * i;
      img.pixels[i] = Color(srgbToLinear(p[0] / 65535.0f), srgbToLinear(p[1] / 65535.0f),
                            srgbToLinear(p[2] / 65535.0f));
    }
  } else {
    std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load_from_file(f, &w, &h, &channelsInFile, 3),
                                                  &stbi_image_free);
    if (!data) throw std::runtime_error(std::string("PNG decoder: ") + stbi_failure_reason());
    std::array<float, 256> lut{};
    for (int i = 0; i < 256; ++i) lut[i] = srgbToLinear(float(i) / 255.0f);
    img = Image(w, h);
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
      const stbi_uc* p = data.get() + 3 * i;
      img.pixels[i] = Color(lut[p[0]], lut[p[1]], lut[p[2]]);
    }
  }
  return img;
}

Image readExr(const std::string& path) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i dw = file.header().dataWindow();
  const long long w64 = static_cast<long long>(dw.max.x) - dw.min.x + 1;
  const long long h64 = static_cast<long long>(dw.max.y) - dw.min.y + 1;
  if (w64 <= 0 || h64 <= 0 || w64 > std::numeric_limits<int>::max() || h64 > std::numeric_limits<int>::max())
    throw std::runtime_error("invalid data window");
  Image img(static_cast<int>(w64), static_cast<int>(h64));
  const Imf::ChannelList& channels = file.header().channels();
  const bool hasRgb = channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
  const bool hasY = channels.findChannel("Y") != nullptr;
  if (!hasRgb && !hasY) throw std::runtime_error("no R, G, B or Y channel");

  const std::size_t xs = sizeof(Color), ys = sizeof(Color) * static_cast<std::size_t>(img.width);
  char* base = reinterpret_cast<char*>(img.pixels.data());
  Imf::FrameBuffer fb;
  // Slice::Make places the buffer's first element at the data window's origin (absolute EXR coordinates).
  if (hasRgb) {
    fb.insert("R", Imf::Slice::Make(Imf::FLOAT, base + offsetof(Color, r), dw, xs, ys));
    fb.insert("G", Imf::Slice::Make(Imf::FLOAT, base + offsetof(Color, g), dw, xs, ys));
    fb.insert("B", Imf::Slice::Make(Imf::FLOAT, base + offsetof(Color, b), dw, xs, ys));
  } else {
    fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, base + offsetof(Color, r), dw, xs, ys));
  }
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  if (!hasRgb)
    for (Color& c : img.pixels) c.g = c.b = c.r;
  return img;
}

}  // namespace

bool isSupportedImageExtension(const std::string& path) { return formatOf(path) != Format::Unknown; }

bool hasPngExtension(const std::string& path) { return formatOf(path) == Format::Png; }

std::string encodeImage(const std::string& path, const Image& img) {
  const Format format = formatOf(path);
  if (format == Format::Unknown) throw std::runtime_error("cannot write image: " + unsupportedMessage(path));
  if (img.width <= 0 || img.height <= 0 ||
      img.pixels.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height))
    throw std::runtime_error("cannot write image '" + path + "': empty or inconsistent image (" +
                             std::to_string(img.width) + "x" + std::to_string(img.height) + ")");
  return format == Format::Png ? encodePng(path, img) : encodeExr(path, img);
}

void writeImage(const std::string& path, const Image& img) { writeTextFileAtomically(path, encodeImage(path, img)); }

Image readImage(const std::string& path) {
  const Format format = formatOf(path);
  try {
    if (format == Format::Unknown) throw std::runtime_error(unsupportedMessage(path));
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw std::runtime_error("no such file");
    if (std::filesystem::is_directory(path, ec)) throw std::runtime_error("is a directory");
    return format == Format::Png ? readPng(path) : readExr(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read image '" + path + "': " + e.what());
  }
}

}  // namespace ct
