// Atomic file writes: hidden temporaries in the target's folder, checked writes, fsync, rename(2).
#include "io/atomic_file.h"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ct {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& target, const std::string& why) {
  throw std::runtime_error("cannot write '" + target + "': " + why);
}

// ---------------------------------------------------------------------------------------------------------
// The temporaries in progress, for the signal handler: fixed slots (no allocation, lock-free), each holding a
// path once its state is kReady. Only async-signal-safe calls run in the handler (unlink, signal, sigmask, raise).

constexpr int kSlots = 64;
constexpr int kFree = 0, kFilling = 1, kReady = 2;
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
Slot g_slots[kSlots];
std::atomic<int> g_commits{0};         // commits in progress (any thread)
std::atomic<int> g_deferredSignal{0};  // a signal that arrived during a commit

/// The slot now holding `path`, or -1 when all are taken (the write still works, only without signal cleanup).
int registerTemporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(kReady);
      return i;
    }
  }
  return -1;
}

void releaseSlot(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree);
}

[[noreturn]] void removeTemporariesAndDie(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load() == kReady) ::unlink(s.path);
  ::signal(sig, SIG_DFL);
  sigset_t set;  // inside the handler the signal is blocked: unblock it so that raise() acts at once
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);  // not reached: the default action of these signals ends the process
}

void onSignal(int sig) {
  if (g_commits.load() > 0) {
    g_deferredSignal.store(sig);
    return;
  }
  removeTemporariesAndDie(sig);
}

/// A fresh hidden name beside `path`. The per-process counter only makes names unique between threads.
std::string temporaryPathFor(const fs::path& path) {
  static std::atomic<unsigned long> counter{0};
  const unsigned long n = counter.fetch_add(1, std::memory_order_relaxed);
  // Built by append: GCC 12 gives a false -Wrestrict warning for `"." + std::string` (GCC bug 105329).
  std::string name(1, '.');
  name.append(path.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append(1, '-').append(std::to_string(n));
  return (path.parent_path() / name).string();
}

/// Creates `tmp` and writes all of `bytes`, checking every write, the fsync and the close.
void writeAllBytes(const std::string& tmp, std::string_view bytes, const std::string& target) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(target, std::strerror(errno));
  auto failClosed = [&](int error) {
    ::close(fd);
    fail(target, std::strerror(error));
  };
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, std::min<size_t>(bytes.size() - done, size_t(1) << 30));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) failClosed(n < 0 ? errno : EIO);
    done += static_cast<size_t>(n);
  }
  // EINVAL: the file system cannot sync (a pipe-like or special file system); the data is still written.
  if (::fsync(fd) != 0 && errno != EINVAL) failClosed(errno);
  if (::close(fd) != 0) fail(target, std::strerror(errno));
}

/// Best-effort flush of the folder entry after a rename (some file systems refuse to sync folders).
void syncFolder(const fs::path& target) {
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

bool sameFile(const std::string& a, const std::string& b) {
  auto identity = [](const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? fs::absolute(path).lexically_normal() : p;
  };
  return identity(a) == identity(b);
}

void removeTemporariesOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

std::string unwritableTargetReason(const std::string& path) {
  const fs::path target(path);
  if (target.filename().empty()) return "cannot write '" + path + "': not a file name";
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::is_directory(st)) return "cannot write '" + path + "': is a directory";
  if (fs::exists(st) && !fs::is_regular_file(st))
    return "cannot write '" + path + "': is not a regular file (a device, FIFO or socket); refusing to replace it";
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(folder, ec))
    return "cannot write '" + path + "': folder '" + folder.string() + "' does not exist";
  return {};
}

OutputFiles::~OutputFiles() {
  for (const Pending& p : m_pending) {
    ::unlink(p.temporary.c_str());
    releaseSlot(p.slot);
  }
}

void OutputFiles::add(const std::string& path, std::string_view bytes) {
  if (const std::string why = unwritableTargetReason(path); !why.empty()) throw std::runtime_error(why);
  for (const Pending& p : m_pending)
    if (sameFile(p.target, path))
      fail(path, "the same file as the output '" + p.target + "' of this command");
  const std::string tmp = temporaryPathFor(fs::path(path));
  const int slot = registerTemporary(tmp);
  try {
    writeAllBytes(tmp, bytes, path);
  } catch (...) {
    ::unlink(tmp.c_str());
    releaseSlot(slot);
    throw;
  }
  m_pending.push_back({path, tmp, slot});
}

void OutputFiles::commit() {
  g_commits.fetch_add(1);
  size_t done = 0;
  std::string error;
  for (; done < m_pending.size(); ++done) {
    const Pending& p = m_pending[done];
    if (const std::string why = unwritableTargetReason(p.target); !why.empty()) {
      error = why;
      break;
    }
    if (std::rename(p.temporary.c_str(), p.target.c_str()) != 0) {
      error = "cannot write '" + p.target + "': rename failed: " + std::strerror(errno);
      break;
    }
    releaseSlot(p.slot);
  }
  if (!error.empty())
    for (size_t i = 0; i < done; ++i) ::unlink(m_pending[i].target.c_str());
  else
    for (const Pending& p : m_pending) syncFolder(p.target);
  m_pending.erase(m_pending.begin(), m_pending.begin() + static_cast<std::ptrdiff_t>(done));
  if (g_commits.fetch_sub(1) == 1)
    if (const int sig = g_deferredSignal.exchange(0); sig != 0) removeTemporariesAndDie(sig);
  if (!error.empty()) throw std::runtime_error(error);
}

void writeTextFileAtomically(const std::string& path, std::string_view text) {
  OutputFiles out;
  out.add(path, text);
  out.commit();
}

}  // namespace ct
