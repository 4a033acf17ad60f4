// Writing files so that readers never see a half-written result: write a hidden temporary beside the target,
// then rename it over the target (rename(2) is atomic within one file system).
#pragma once

#include <functional>
#include <string>

namespace ct {

/// Writes a file by calling write(tmpPath) on a temporary file in the same folder as `path`, then renames it
/// over `path`. On any exception the temporary is removed and the exception propagates: no partial file ever
/// appears at `path` (an existing file at `path` is left untouched). The temporary name is hidden and unique
/// within and across processes: ".<name>.tmp-<pid>-<counter>". `write` must create the file at tmpPath; if it
/// returns without doing so, std::runtime_error is thrown. The data is flushed (fsync) before the rename.
/// Errors of the rename itself are std::runtime_error naming `path`.
void writeFileAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

/// Why writeFileAtomically(path, ...) is bound to fail, or "" when it can be tried: the folder of `path` must exist
/// and `path` must not be a folder. Lets a command refuse before hours of work; permissions are only found out by
/// writing. The reason reads "cannot write '<path>': <why>".
std::string unwritableTargetReason(const std::string& path);

/// Writes `text` verbatim (binary mode, no newline translation) to `path` atomically, as writeFileAtomically.
/// Throws std::runtime_error naming `path` when the folder is missing or unwritable.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace ct
