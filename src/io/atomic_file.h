// Writing files so that readers never see a half-written result: write a hidden temporary beside the target,
// checking every write, fsync and close, then rename it over the target (rename(2) is atomic within one file
// system). Several outputs of one command are written as a set: all temporaries first, then all renames.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ct {

/// Installs SIGINT, SIGTERM and SIGHUP handlers that remove the temporaries of writes in progress and then end
/// the process by the same signal (its default action). During OutputFiles::commit the signal is held back until
/// every rename is done, so a set of outputs appears whole or not at all. Called once by the command-line tool.
void removeTemporariesOnSignals();

/// Why a file cannot be written at `path`, or "" when it can be tried: the folder must exist, and `path` must be
/// a new name or an existing regular file (not a folder, device, FIFO or socket). Lets a command refuse before
/// hours of work; permissions and free space are only found out by writing. Reads "cannot write '<path>': <why>".
std::string unwritableTargetReason(const std::string& path);

/// True when `a` and `b` name the same file (symbolic links and ".." resolved; the files need not exist).
bool sameFile(const std::string& a, const std::string& b);

/// Output files written together. add() writes each to its own hidden temporary in the target's folder
/// (".<name>.tmp-<pid>-<counter>", unique within and across processes); commit() renames them all into place.
/// Until commit succeeds nothing appears at any target; temporaries left uncommitted are removed by the
/// destructor (and by the signal handlers above).
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  /// Writes `bytes` to the temporary of `path`. Throws std::runtime_error "cannot write '<path>': <why>" when the
  /// target is unwritable (unwritableTargetReason), names the same file as an earlier add() of this set, or any
  /// write, fsync or close fails (a full disk: "No space left on device").
  void add(const std::string& path, std::string_view bytes);

  /// Renames every temporary over its target, in the order added. If a rename fails, the targets this commit
  /// already replaced are removed and std::runtime_error naming the failed target is thrown.
  void commit();

 private:
  struct Pending {
    std::string target, temporary;
    int slot;  ///< index in the signal handler's list of temporaries
  };
  std::vector<Pending> m_pending;
};

/// Writes `text` (any bytes, verbatim) to `path` atomically: a set of one OutputFiles.
void writeTextFileAtomically(const std::string& path, std::string_view text);

}  // namespace ct
