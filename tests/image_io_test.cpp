// PNG/EXR reading and writing, the sRGB curve, and atomic writes.
#include <gtest/gtest.h>
#include <stb/stb_image_write.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rng.h"
#include "io/atomic_file.h"
#include "io/image.h"
#include "io/image_io.h"

using namespace ct;
namespace fs = std::filesystem;

namespace {

/// A fresh empty folder per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_path = fs::temp_directory_path() /
             ("conetrace_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(m_path);
    fs::create_directories(m_path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  std::string file(const std::string& name) const { return (m_path / name).string(); }
  /// Names of everything in the folder (hidden files included).
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(m_path)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path m_path;
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

/// Runs f and returns the std::runtime_error message it throws ("" if it throws nothing).
template <class F>
std::string runtimeErrorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// ---- A minimal PNG encoder (stored deflate blocks) to make files stb_image_write cannot: 16-bit, grey+alpha.
void putU32be(std::string& s, std::uint32_t v) {
  for (int sh = 24; sh >= 0; sh -= 8) s.push_back(char((v >> sh) & 0xff));
}
std::uint32_t crc32(const std::string& data) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char byte : data) {
    c ^= byte;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}
void putChunk(std::string& png, const std::string& type, const std::string& data) {
  putU32be(png, std::uint32_t(data.size()));
  const std::string body = type + data;
  png += body;
  putU32be(png, crc32(body));
}
/// PNG of 16-bit samples, `channels` per pixel (colour type 0 grey, 4 grey+alpha, 2 RGB, 6 RGBA).
std::string makePng16(int w, int h, int colourType, int channels, const std::vector<std::uint16_t>& samples) {
  std::string raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    for (int i = 0; i < w * channels; ++i) {
      const std::uint16_t v = samples[std::size_t(y) * w * channels + i];
      raw.push_back(char(v >> 8));
      raw.push_back(char(v & 0xff));
    }
  }
  std::string z = {char(0x78), char(0x01)};
  z.push_back(1);  // final stored block (raw is far below 65535 bytes here)
  const auto len = std::uint16_t(raw.size());
  z.push_back(char(len & 0xff));
  z.push_back(char(len >> 8));
  z.push_back(char(~len & 0xff));
  z.push_back(char((~len >> 8) & 0xff));
  z += raw;
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  putU32be(z, (b << 16) | a);
  std::string ihdr;
  putU32be(ihdr, std::uint32_t(w));
  putU32be(ihdr, std::uint32_t(h));
  ihdr += {char(16), char(colourType), 0, 0, 0};
  std::string png = {char(0x89), 'P', 'N', 'G', '\r', '\n', char(0x1a), '\n'};
  putChunk(png, "IHDR", ihdr);
  putChunk(png, "IDAT", z);
  putChunk(png, "IEND", "");
  return png;
}

// ---- A minimal EXR writer (OpenEXR 2.0 file layout, single part, scan lines, no compression) for a Y-only
// file with a data window not at the origin, written independently of our OpenEXR-based writer.
void putI32le(std::string& s, std::int32_t v) {
  for (int sh = 0; sh < 32; sh += 8) s.push_back(char((std::uint32_t(v) >> sh) & 0xff));
}
void putF32le(std::string& s, float f) {
  std::int32_t v;
  std::memcpy(&v, &f, 4);
  putI32le(s, v);
}
void putAttr(std::string& s, const std::string& name, const std::string& type, const std::string& value) {
  s += name;
  s.push_back(0);
  s += type;
  s.push_back(0);
  putI32le(s, std::int32_t(value.size()));
  s += value;
}
std::string makeYOnlyExr(int x0, int y0, int w, int h, const std::vector<float>& values) {
  std::string s;
  putI32le(s, 20000630);  // magic
  putI32le(s, 2);         // version 2, scan-line single part
  std::string chlist = "Y";
  chlist.push_back(0);
  putI32le(chlist, 2);  // FLOAT
  chlist += {0, 0, 0, 0};  // pLinear + reserved
  putI32le(chlist, 1);
  putI32le(chlist, 1);
  chlist.push_back(0);
  std::string box;
  for (int v : {x0, y0, x0 + w - 1, y0 + h - 1}) putI32le(box, v);
  std::string v2f, one;
  putF32le(v2f, 0);
  putF32le(v2f, 0);
  putF32le(one, 1);
  putAttr(s, "channels", "chlist", chlist);
  putAttr(s, "compression", "compression", std::string(1, '\0'));
  putAttr(s, "dataWindow", "box2i", box);
  putAttr(s, "displayWindow", "box2i", box);
  putAttr(s, "lineOrder", "lineOrder", std::string(1, '\0'));
  putAttr(s, "pixelAspectRatio", "float", one);
  putAttr(s, "screenWindowCenter", "v2f", v2f);
  putAttr(s, "screenWindowWidth", "float", one);
  s.push_back(0);  // end of header
  const std::size_t tableStart = s.size();
  const std::size_t blockSize = 8 + 4 * std::size_t(w);
  for (int y = 0; y < h; ++y) {
    const std::uint64_t off = tableStart + 8 * std::size_t(h) + blockSize * std::size_t(y);
    for (int sh = 0; sh < 64; sh += 8) s.push_back(char((off >> sh) & 0xff));
  }
  for (int y = 0; y < h; ++y) {
    putI32le(s, y0 + y);
    putI32le(s, 4 * w);
    for (int x = 0; x < w; ++x) putF32le(s, values[std::size_t(y) * w + x]);
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------- sRGB curve

TEST(ImageIo, SrgbCurveKnownValues) {
  EXPECT_EQ(linearToSrgb(0.0f), 0.0f);
  EXPECT_EQ(srgbToLinear(0.0f), 0.0f);
  EXPECT_NEAR(linearToSrgb(1.0f), 1.0f, 1e-6);
  EXPECT_NEAR(srgbToLinear(1.0f), 1.0f, 1e-6);
  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.735357
  EXPECT_NEAR(linearToSrgb(0.5f), 0.735357f, 1e-5);
  EXPECT_NEAR(srgbToLinear(0.735357f), 0.5f, 1e-5);
  // ((0.5 + 0.055) / 1.055)^2.4 = 0.214041
  EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5);
  // Linear segment below 0.0031308 (encoded: below 0.04045): slope 12.92 exactly.
  EXPECT_NEAR(linearToSrgb(0.001f), 0.01292f, 1e-7);
  EXPECT_NEAR(linearToSrgb(0.003f), 0.03876f, 1e-7);
  EXPECT_NEAR(srgbToLinear(0.02f), 0.02f / 12.92f, 1e-9);
  // The two pieces meet (the curve is continuous to within the standard's rounding of the constants).
  EXPECT_NEAR(linearToSrgb(0.0031308f), 1.055f * std::pow(0.0031308f, 1 / 2.4f) - 0.055f, 1e-5);
  for (int i = 0; i <= 1000; ++i) {
    const float v = float(i) / 1000;
    EXPECT_NEAR(srgbToLinear(linearToSrgb(v)), v, 2e-6) << v;
  }
}

// ---------------------------------------------------------------------------------------------- round trips

TEST(ImageIo, ExrRoundTripIsExactForFloats) {
  TempDir dir;
  Image img(7, 5);
  Rng rng(11);
  for (Color& c : img.pixels) c = Color(rng.nextFloat() * 10 - 2, rng.nextFloat() * 1e-4f, rng.nextFloat() * 1e5f);
  img.at(0, 0) = Color(0, -0.0f, std::numeric_limits<float>::denorm_min());
  img.at(6, 4) = Color(65504.5f, 1e30f, -1e-30f);  // outside half range: must survive as float
  const std::string path = dir.file("round.exr");
  writeImage(path, img);
  const Image back = readImage(path);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      EXPECT_EQ(back.at(x, y).r, img.at(x, y).r) << x << "," << y;
      EXPECT_EQ(back.at(x, y).g, img.at(x, y).g) << x << "," << y;
      EXPECT_EQ(back.at(x, y).b, img.at(x, y).b) << x << "," << y;
    }
}

TEST(ImageIo, PngRoundTripWithinHalfACodeInSrgb) {
  TempDir dir;
  Image img(9, 4);
  Rng rng(5);
  for (Color& c : img.pixels) c = Color(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
  img.at(8, 0) = Color(1, 0, 0);  // orientation markers: top-right red, bottom-left green
  img.at(0, 3) = Color(0, 1, 0);
  const std::string path = dir.file("UPPER.PNG");  // extension is case-insensitive
  writeImage(path, img);
  const Image back = readImage(path);
  ASSERT_EQ(back.width, 9);
  ASSERT_EQ(back.height, 4);
  // Rounding to the nearest 8-bit code: at most 0.5/255 in sRGB space (plus float slack).
  const double tol = 0.5 / 255 + 1e-5;
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    EXPECT_NEAR(linearToSrgb(back.pixels[i].r), linearToSrgb(img.pixels[i].r), tol) << i;
    EXPECT_NEAR(linearToSrgb(back.pixels[i].g), linearToSrgb(img.pixels[i].g), tol) << i;
    EXPECT_NEAR(linearToSrgb(back.pixels[i].b), linearToSrgb(img.pixels[i].b), tol) << i;
  }
  EXPECT_EQ(back.at(8, 0), Color(1, 0, 0));
  EXPECT_EQ(back.at(0, 3), Color(0, 1, 0));
}

TEST(ImageIo, PngClampsOutOfRangeValues) {
  TempDir dir;
  Image img(3, 1);
  img.at(0, 0) = Color(2.0f, -1.0f, std::numeric_limits<float>::quiet_NaN());
  img.at(1, 0) = Color(std::numeric_limits<float>::infinity(), 1.0001f, -std::numeric_limits<float>::infinity());
  img.at(2, 0) = Color(0.5f);
  const std::string path = dir.file("clamp.png");
  writeImage(path, img);
  const Image back = readImage(path);
  EXPECT_EQ(back.at(0, 0), Color(1, 0, 0));
  EXPECT_EQ(back.at(1, 0), Color(1, 1, 0));
  // 0.5 linear -> sRGB 0.735357 -> code 188 -> back to linear
  EXPECT_FLOAT_EQ(back.at(2, 0).r, srgbToLinear(188.0f / 255));
}

TEST(ImageIo, ReadsGreyAlphaAnd16BitPng) {
  TempDir dir;
  // 8-bit grey written by stb directly: expanded to RGB.
  const unsigned char grey[4] = {0, 128, 255, 64};
  const std::string greyPath = dir.file("grey.png");
  ASSERT_NE(stbi_write_png(greyPath.c_str(), 2, 2, 1, grey, 2), 0);
  const Image g = readImage(greyPath);
  ASSERT_EQ(g.width, 2);
  ASSERT_EQ(g.height, 2);
  EXPECT_EQ(g.at(1, 0), Color(srgbToLinear(128.0f / 255)));
  EXPECT_EQ(g.at(1, 1), Color(srgbToLinear(64.0f / 255)));

  // 8-bit RGBA: alpha ignored, not composited.
  const unsigned char rgba[8] = {255, 0, 0, 0, 0, 0, 255, 128};
  const std::string rgbaPath = dir.file("rgba.png");
  ASSERT_NE(stbi_write_png(rgbaPath.c_str(), 2, 1, 4, rgba, 8), 0);
  const Image c = readImage(rgbaPath);
  EXPECT_EQ(c.at(0, 0), Color(1, 0, 0));
  EXPECT_EQ(c.at(1, 0), Color(0, 0, 1));

  // 16-bit RGB: full 16-bit precision decoded.
  const std::string rgb16 = dir.file("rgb16.png");
  writeAll(rgb16, makePng16(2, 1, 2, 3, {65535, 0, 32768, 1000, 20000, 65535}));
  const Image r = readImage(rgb16);
  ASSERT_EQ(r.width, 2);
  EXPECT_FLOAT_EQ(r.at(0, 0).r, 1.0f);
  EXPECT_FLOAT_EQ(r.at(0, 0).g, 0.0f);
  EXPECT_FLOAT_EQ(r.at(0, 0).b, srgbToLinear(32768.0f / 65535));
  EXPECT_FLOAT_EQ(r.at(1, 0).r, srgbToLinear(1000.0f / 65535));
  EXPECT_FLOAT_EQ(r.at(1, 0).g, srgbToLinear(20000.0f / 65535));

  // 16-bit grey + alpha: grey expanded, alpha dropped.
  const std::string ga16 = dir.file("ga16.png");
  writeAll(ga16, makePng16(1, 2, 4, 2, {40000, 0, 123, 65535}));
  const Image ga = readImage(ga16);
  ASSERT_EQ(ga.height, 2);
  EXPECT_EQ(ga.at(0, 0), Color(srgbToLinear(40000.0f / 65535)));
  EXPECT_EQ(ga.at(0, 1), Color(srgbToLinear(123.0f / 65535)));
}

TEST(ImageIo, ReadsLuminanceOnlyExrWithOffsetDataWindow) {
  TempDir dir;
  const std::string path = dir.file("y.exr");
  writeAll(path, makeYOnlyExr(10, -3, 3, 2, {0.25f, 1.5f, -2.0f, 7.0f, 0.0f, 1e-3f}));
  const Image img = readImage(path);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img.at(0, 0), Color(0.25f));
  EXPECT_EQ(img.at(1, 0), Color(1.5f));
  EXPECT_EQ(img.at(2, 0), Color(-2.0f));
  EXPECT_EQ(img.at(0, 1), Color(7.0f));
  EXPECT_EQ(img.at(2, 1), Color(1e-3f));
}

// ---------------------------------------------------------------------------------------------- errors

TEST(ImageIo, UnknownExtensionIsRejected) {
  TempDir dir;
  EXPECT_TRUE(isSupportedImageExtension("a.png"));
  EXPECT_TRUE(isSupportedImageExtension("dir.x/A.PNG"));
  EXPECT_TRUE(isSupportedImageExtension("b.Exr"));
  EXPECT_FALSE(isSupportedImageExtension("a.png.bak"));
  EXPECT_FALSE(isSupportedImageExtension("png"));
  EXPECT_FALSE(isSupportedImageExtension("a.jpg"));
  const std::string path = dir.file("out.jpg");
  const std::string msg = runtimeErrorOf([&] { writeImage(path, Image(2, 2)); });
  EXPECT_NE(msg.find(".jpg"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".png"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".exr"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(dir.entries().empty());
  const std::string readMsg = runtimeErrorOf([&] { readImage(path); });
  EXPECT_EQ(readMsg.rfind("cannot read image '" + path + "': ", 0), 0u) << readMsg;
}

TEST(ImageIo, ReadingMissingOrGarbageFileFails) {
  TempDir dir;
  const std::string missing = dir.file("missing.png");
  std::string msg = runtimeErrorOf([&] { readImage(missing); });
  EXPECT_EQ(msg.rfind("cannot read image '" + missing + "': ", 0), 0u) << msg;

  for (const std::string name : {"garbage.png", "garbage.exr"}) {
    const std::string path = dir.file(name);
    writeAll(path, "this is not an image at all, just some text bytes");
    msg = runtimeErrorOf([&] { readImage(path); });
    EXPECT_EQ(msg.rfind("cannot read image '" + path + "': ", 0), 0u) << msg;
  }
  // A real PNG and a real EXR cut short.
  const std::string good = dir.file("good.png"), goodExr = dir.file("good.exr");
  writeImage(good, Image(16, 16, Color(0.3f)));
  writeImage(goodExr, Image(16, 16, Color(0.3f)));
  for (const std::string& src : {good, goodExr}) {
    const std::string bytes = readAll(src);
    const std::string cut = dir.file("cut" + fs::path(src).extension().string());
    writeAll(cut, bytes.substr(0, bytes.size() / 2));
    msg = runtimeErrorOf([&] { readImage(cut); });
    EXPECT_EQ(msg.rfind("cannot read image '" + cut + "': ", 0), 0u) << msg;
  }
}

TEST(ImageIo, WriteIntoMissingFolderFailsAndNamesPath) {
  TempDir dir;
  for (const std::string name : {"nope/out.png", "nope/out.exr"}) {
    const std::string path = dir.file(name);
    const std::string msg = runtimeErrorOf([&] { writeImage(path, Image(2, 2)); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIo, FailedRenameLeavesNoTemporary) {
  TempDir dir;
  // The target is an existing folder: the image is encoded, but the final rename must fail.
  const std::string path = dir.file("taken.png");
  fs::create_directory(path);
  const std::string msg = runtimeErrorOf([&] { writeImage(path, Image(4, 4, Color(0.5f))); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken.png"});
}

TEST(ImageIo, EmptyImageIsRejected) {
  TempDir dir;
  const std::string path = dir.file("empty.png");
  EXPECT_THROW(writeImage(path, Image()), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(Image(-1, 3), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------- atomic files

TEST(AtomicFile, UncommittedOutputsLeaveNoFileBehind) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  {
    OutputFiles out;
    out.add(path, "written but never committed");
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_TRUE(dir.entries().empty());

  // An existing file is left untouched by a replacement that is not committed.
  writeTextFileAtomically(path, "old");
  {
    OutputFiles out;
    out.add(path, "new");
  }
  EXPECT_EQ(readAll(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, TemporariesAreHiddenUniqueAndBesideTheTargets) {
  TempDir dir;
  const std::string a = dir.file("result.png"), b = dir.file("stats.json");
  OutputFiles out;
  out.add(a, "image");
  out.add(b, "stats");
  const std::vector<std::string> tmps = dir.entries();
  ASSERT_EQ(tmps.size(), 2u);
  EXPECT_NE(tmps[0], tmps[1]);
  for (const std::string& t : tmps)
    EXPECT_TRUE(t.rfind(".result.png.tmp-" + std::to_string(::getpid()) + "-", 0) == 0 ||
                t.rfind(".stats.json.tmp-" + std::to_string(::getpid()) + "-", 0) == 0) << t;
  out.commit();
  EXPECT_EQ(readAll(a), "image");
  EXPECT_EQ(readAll(b), "stats");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"result.png", "stats.json"}));
}

TEST(AtomicFile, UnwritablePathThrowsAndLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("missing_folder/out.txt");
  const std::string msg = runtimeErrorOf([&] { writeTextFileAtomically(path, "x"); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(dir.entries().empty());
}

// `-o x.png --stats-json x.png` overwrote the image with the JSON (exit 0): one set never writes a file twice,
// also when the second name reaches it through "..".
TEST(AtomicFile, TheSameTargetTwiceInOneSetIsRefused) {
  TempDir dir;
  fs::create_directory(dir.file("sub"));
  OutputFiles out;
  out.add(dir.file("x.png"), "image");
  const std::string other = dir.file("sub/../x.png");
  EXPECT_EQ(runtimeErrorOf([&] { out.add(other, "json"); }),
            "cannot write '" + other + "': the same file as the output '" + dir.file("x.png") + "' of this command");
}

// A FIFO (or device) named *.png was replaced by a regular file: outputs go only over regular files or new names.
TEST(AtomicFile, NonRegularTargetsAreNotReplaced) {
  TempDir dir;
  const std::string fifo = dir.file("pipe.png");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(runtimeErrorOf([&] { writeTextFileAtomically(fifo, "x"); }),
            "cannot write '" + fifo + "': is not a regular file (a device, FIFO or socket); refusing to replace it");
  EXPECT_EQ(runtimeErrorOf([&] { writeTextFileAtomically("/dev/null", "x"); }),
            "cannot write '/dev/null': is not a regular file (a device, FIFO or socket); refusing to replace it");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"pipe.png"});
}

// A write that fails part-way (here the file-size limit, EFBIG, standing in for a full disk) is an error, and
// neither the target nor a temporary is left.
TEST(AtomicFile, FailingWriteLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("big.bin");
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* previous = ::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string msg = runtimeErrorOf([&] { writeTextFileAtomically(path, std::string(5000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::signal(SIGXFSZ, previous);
  EXPECT_EQ(msg, "cannot write '" + path + "': File too large");
  EXPECT_TRUE(dir.entries().empty());
}

// SIGINT while an output's temporary exists (the PNG write) left ".NAME.png.tmp-PID-0" behind. The handlers
// remove the temporaries and end the process by the signal.
TEST(AtomicFile, SignalRemovesTemporariesInProgress) {
  TempDir dir;
  const std::string path = dir.file("out.png");
  for (int sig : {SIGINT, SIGTERM}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      removeTemporariesOnSignals();
      OutputFiles out;
      out.add(path, "encoded image");
      ::raise(sig);
      ::_exit(0);  // reached only if the handler failed to end the process
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_TRUE(dir.entries().empty());
  }
}

TEST(AtomicFile, TextFileIsWrittenVerbatim) {
  TempDir dir;
  const std::string path = dir.file("t.txt");
  const std::string text = std::string("line 1\r\nline 2\n") + '\0' + "after nul";
  writeTextFileAtomically(path, text);
  EXPECT_EQ(readAll(path), text);
}
