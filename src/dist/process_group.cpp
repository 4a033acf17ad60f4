#include "dist/process_group.h"

#include <fmt/core.h>

#include <cstdlib>
#include <stdexcept>

#include "dist/mpi_group.h"

namespace ct {
namespace {

/// The world size mpirun announces in the environment (OpenMPI, or PMI/PMIx-based launchers); 0 when absent.
int launcherWorldSize() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(var)) return std::atoi(v);
  return 0;
}

class SingleProcess final : public ProcessGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int agree(int code, const std::string& message) override {
    if (code != 0 && !message.empty()) fmt::print(stderr, "{}\n", message);
    return code;
  }
  RenderResult render(const Scene& scene, const RenderOptions& options) override {
    return renderScene(scene, options);
  }
};

}  // namespace

std::unique_ptr<ProcessGroup> ProcessGroup::fromEnvironment() {
  const int launched = launcherWorldSize();
  if (launched > 0 && mpiAvailable()) return makeMpiGroup();
  if (launched > 1)
    throw std::runtime_error("started by mpirun with several ranks, but this conetrace was built without MPI "
                             "(configure with libopenmpi-dev installed and -DCONETRACE_MPI=ON)");
  return std::make_unique<SingleProcess>();
}

}  // namespace ct
