#include "materials/texture.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "io/input_file.h"

namespace ct {
namespace {

/// The backend plugin, loaded on first use; `error` says why when it could not be.
struct LoadedBackend {
  const TextureBackend* backend = nullptr;
  std::string error;
};

/// This process's plugin locations: the environment's override, the folder of the binary holding this code, and
/// the paths configured at build time (CONETRACE_PLUGIN_RELATIVE is relative to bindir).
TexturePluginLocations pluginLocations() {
  TexturePluginLocations where;
  if (const char* env = std::getenv(kTexturePluginEnv)) where.override = env;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&textureProblem), &info) && info.dli_fname)
    where.binaryDir = std::filesystem::path(info.dli_fname).parent_path();
  where.relative = CONETRACE_PLUGIN_RELATIVE;
  where.buildPath = CONETRACE_PLUGIN_BUILD_PATH;
  where.installPath = CONETRACE_PLUGIN_INSTALL_PATH;
  return where;
}

LoadedBackend loadBackend() {
  std::string tried;
  for (const std::filesystem::path& path : texturePluginSearchPath(pluginLocations())) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      tried += fmt::format("{}'{}' (missing)", tried.empty() ? "" : ", ", path.string());
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept open for the rest of the process
    const char* why = handle ? nullptr : dlerror();
    auto* entry = handle ? reinterpret_cast<TextureBackend* (*)()>(dlsym(handle, kTextureBackendEntry)) : nullptr;
    if (entry) return {entry(), {}};
    tried += fmt::format("{}'{}' ({})", tried.empty() ? "" : ", ", path.string(),
                         why ? why : "no texture backend entry point");
  }
  return {nullptr, fmt::format("cannot be read: texture support (the OpenImageIO plugin) is not available; tried {}",
                               tried)};
}

const LoadedBackend& backend() {
  static const LoadedBackend loaded = loadBackend();
  return loaded;
}

}  // namespace

std::vector<std::filesystem::path> texturePluginSearchPath(const TexturePluginLocations& where) {
  if (!where.override.empty()) return {where.override};
  std::vector<std::filesystem::path> paths;
  if (!where.binaryDir.empty()) paths.push_back(where.binaryDir / where.relative);
  paths.emplace_back(where.buildPath);
  paths.emplace_back(where.installPath);
  return paths;
}

std::string textureProblem(const TextureSource& t) {
  if (!t.bytes)
    if (std::string why = inputFileProblem(t.path, kMaxMeshFileBytes); !why.empty()) return why;
  const LoadedBackend& b = backend();
  if (!b.backend) return b.error;
  return b.backend->imageProblem(t, kMaxTextureSide);
}

TextureLookup::TextureLookup(const std::vector<TextureSource>& textures) {
  const LoadedBackend& b = backend();
  if (!b.backend) throw std::runtime_error("textures " + b.error);
  m_sampler = b.backend->open(textures);
}

TextureLookup::~TextureLookup() = default;

Color TextureLookup::lookup(uint32_t index, const TextureFootprint& f) const { return m_sampler->lookup(index, f); }

}  // namespace ct
