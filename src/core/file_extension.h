// The extension of a file name, lower-cased, as every format choice by file name reads it.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace ct {

/// ".png" for "a/B.PNG", "" for a name without an extension.
inline std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace ct
