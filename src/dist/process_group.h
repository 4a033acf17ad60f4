// The processes one render runs on: this process alone, or every rank of an MPI job (`mpirun -np N conetrace
// render ...`) when conetrace is built with MPI. The render command is written once against this interface.
#pragma once

#include <memory>
#include <string>

#include "render/renderer.h"

namespace ct {

class ProcessGroup {
 public:
  /// The MPI job this process was started in by mpirun/mpiexec (joined here), else a group of one. Throws
  /// std::runtime_error when started by mpirun with several ranks but built without MPI.
  static std::unique_ptr<ProcessGroup> fromEnvironment();
  virtual ~ProcessGroup() = default;

  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool isRoot() const { return rank() == 0; }

  /// Collective: every rank passes its exit code (0 = fine) and its message for a failure. Returns the largest
  /// code on every rank; rank 0 prints one message on stderr: its own, else the first failing rank's (named),
  /// so a bad scene read by every rank is reported once.
  virtual int agree(int code, const std::string& message) = 0;

  /// Collective: renders the scene with its tiles dealt over every rank, each on its own threads. The image is
  /// complete on rank 0 only, where the counters are summed over all ranks and `threads` is their total. A rank
  /// that fails ends the whole job (message on stderr, exit 1) before anything is written.
  virtual RenderResult render(const Scene& scene, const RenderOptions& options) = 0;
};

}  // namespace ct
