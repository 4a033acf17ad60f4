// Atomic file writes: hidden temporary in the target's folder, fsync, rename(2).
#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ct {

namespace {

namespace fs = std::filesystem;

/// A fresh hidden name beside `path`. The per-process counter is the only shared state here; it only makes
/// names unique between threads and never influences what is written.
std::string temporaryPathFor(const fs::path& path) {
  static std::atomic<unsigned long> counter{0};
  const unsigned long n = counter.fetch_add(1, std::memory_order_relaxed);
  // Built by append: GCC 12 gives a false -Wrestrict warning for `"." + std::string` (GCC bug 105329).
  std::string name(1, '.');
  name.append(path.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append(1, '-').append(std::to_string(n));
  return (path.parent_path() / name).string();
}

/// Flushes a file (or folder) to disk; best effort, failures are ignored (some file systems refuse it).
void syncPath(const std::string& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write) {
  const fs::path target(path);
  if (target.filename().empty()) throw std::runtime_error("cannot write '" + path + "': not a file name");
  const std::string tmp = temporaryPathFor(target);
  try {
    write(tmp);
    std::error_code ec;
    if (!fs::is_regular_file(tmp, ec))
      throw std::runtime_error("cannot write '" + path + "': the writer produced no file");
    syncPath(tmp, false);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot write '" + path + "': rename failed: " + std::strerror(errno));
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);  // never throws; the original exception is what matters
    throw;
  }
  const fs::path folder = target.parent_path();
  syncPath(folder.empty() ? std::string(".") : folder.string(), true);
}

std::string unwritableTargetReason(const std::string& path) {
  const fs::path target(path);
  if (target.filename().empty()) return "cannot write '" + path + "': not a file name";
  std::error_code ec;
  if (fs::is_directory(target, ec)) return "cannot write '" + path + "': is a directory";
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(folder, ec))
    return "cannot write '" + path + "': folder '" + folder.string() + "' does not exist";
  return {};
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    const int savedErrno = errno;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed)
      throw std::runtime_error("cannot write '" + path + "': " + std::strerror(ok ? errno : savedErrno));
  });
}

}  // namespace ct
