// Reading and writing images: PNG (8-bit sRGB, via stb) and OpenEXR (32-bit float linear RGB).
#pragma once

#include <string>

#include "core/color.h"  // srgbToLinear, linearToSrgb
#include "io/image.h"

namespace ct {

/// Writes `img` to `path`, format chosen by the extension (case-insensitive):
///  - .png: 8-bit sRGB RGB. Linear values are clamped to [0, 1] (NaN -> 0), passed through the sRGB transfer
///    curve (linearToSrgb) and rounded to the nearest of 0..255.
///  - .exr: 32-bit float linear RGB (OpenEXR, ZIP compression, lossless), values stored unchanged.
/// Anything else: std::runtime_error naming the extension and the choices. The write is atomic and every write
/// is checked (writeTextFileAtomically). Errors (unwritable folder, empty image, ...) are std::runtime_error with the path in
/// the message.
void writeImage(const std::string& path, const Image& img);

/// The bytes writeImage(path, img) writes (the format chosen by the extension of `path`), encoded in memory so
/// that every write of the file itself is checked (OutputFiles). Throws as writeImage.
std::string encodeImage(const std::string& path, const Image& img);

/// Reads an image, format chosen by the extension (case-insensitive):
///  - .png: any 8- or 16-bit PNG. Values are treated as sRGB-encoded (gAMA/iCCP chunks are ignored) and decoded
///    to linear with srgbToLinear; alpha is ignored (not composited), grey is expanded to RGB.
///  - .exr: the R, G, B channels of the first part (a missing one of them reads as 0); a luminance-only (Y)
///    file is expanded to grey RGB. The data window becomes the image (its origin is dropped).
/// Errors: std::runtime_error "cannot read image 'path': reason" (missing file, not a PNG/EXR, corrupt data,
/// unsupported extension).
Image readImage(const std::string& path);

/// True when `path` ends in .png or .exr (case-insensitive), the extensions writeImage/readImage accept.
bool isSupportedImageExtension(const std::string& path);

/// True when `path` ends in .png (case-insensitive): the display-referred output that gets the scene's look.
bool hasPngExtension(const std::string& path);


}  // namespace ct
