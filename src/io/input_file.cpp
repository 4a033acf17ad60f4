#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace ct {
namespace {

namespace fs = std::filesystem;

/// `path` made absolute, with `..` and symbolic links resolved as far as it exists.
fs::path resolvedPath(const std::string& path, std::error_code& ec) { return fs::weakly_canonical(fs::absolute(path), ec); }

/// True when `file` (resolved) lies inside `folder` (resolved).
bool isInside(const fs::path& file, const fs::path& folder) {
  const fs::path relative = file.lexically_relative(folder);
  return !relative.empty() && *relative.begin() != "..";
}

/// The problem of an opened file (by its fstat), or "".
std::string statProblem(const struct stat& st, std::uintmax_t maxBytes) {
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (!S_ISREG(st.st_mode)) return "is not a regular file (a FIFO, device or socket)";
  if (static_cast<std::uintmax_t>(st.st_size) > maxBytes)
    return fmt::format("is {} bytes, more than the limit of {} bytes", st.st_size, maxBytes);
  return {};
}

/// Opens without blocking (O_NONBLOCK: a FIFO without writer would block in open) and checks the type and size
/// on the opened descriptor, so the file checked is the file read. Returns -1 and sets `problem` on failure.
int openInput(const std::string& path, std::uintmax_t maxBytes, std::string& problem) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    problem = errno == ENOENT || errno == ENOTDIR ? "no such file" : fmt::format("cannot open for reading: {}", std::strerror(errno));
    return -1;
  }
  if (problem = statProblem(st, maxBytes); !problem.empty()) return -1;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    problem = fmt::format("cannot open for reading: {}", std::strerror(errno));
    return -1;
  }
  if (::fstat(fd, &st) != 0 || !(problem = statProblem(st, maxBytes)).empty()) {
    if (problem.empty()) problem = fmt::format("cannot open for reading: {}", std::strerror(errno));
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::string inputFileProblem(const std::string& path, std::uintmax_t maxBytes) {
  std::string problem;
  const int fd = openInput(path, maxBytes, problem);
  if (fd >= 0) ::close(fd);
  return problem;
}

std::string readInputFile(const std::string& path, std::uintmax_t maxBytes) {
  std::string problem;
  const int fd = openInput(path, maxBytes, problem);
  if (fd < 0) throw std::runtime_error(problem);
  std::string data;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) problem = fmt::format("error while reading: {}", std::strerror(errno));
    if (n <= 0) break;
    data.append(buffer, static_cast<size_t>(n));
    if (data.size() > maxBytes) {
      problem = fmt::format("is more than the limit of {} bytes", maxBytes);
      break;
    }
  }
  ::close(fd);
  if (!problem.empty()) throw std::runtime_error(problem);
  return data;
}

ReferencedFileCheck checkReferencedFile(const std::string& path, const std::string& meshPath,
                                        const std::vector<std::string>& extraFolders) {
  std::error_code fileEc, meshEc;
  const fs::path file = resolvedPath(path, fileEc);
  const fs::path meshFolder = resolvedPath(meshPath, meshEc).parent_path();
  bool allowed = !fileEc && !meshEc && isInside(file, meshFolder);
  for (const std::string& folder : extraFolders) {
    std::error_code folderEc;
    const fs::path resolved = resolvedPath(folder, folderEc);
    allowed = allowed || (!fileEc && !folderEc && isInside(file, resolved));
  }
  if (!allowed)
    return {fmt::format("it refers to '{}', outside the mesh's folder '{}'{}", path, meshFolder.string(),
                        extraFolders.empty() ? "" : " and the scene's referenced_folders"), false};
  const std::string problem = inputFileProblem(path, kMaxMeshFileBytes);
  if (problem == "no such file") return {fmt::format("it refers to '{}', which does not exist", path), true};
  return {problem.empty() ? "" : fmt::format("'{}' {}", path, problem), false};
}

}  // namespace ct
