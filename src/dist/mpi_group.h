// The MPI process group (mpi_group.cpp, built when MPI is found; mpi_unavailable.cpp otherwise).
#pragma once

#include <memory>

#include "dist/process_group.h"

namespace ct {

/// True when this build has MPI.
bool mpiAvailable();

/// Initialises MPI (MPI_THREAD_FUNNELED: only the calling thread talks to MPI) and returns MPI_COMM_WORLD as a
/// group; MPI is finalised when the group is destroyed.
std::unique_ptr<ProcessGroup> makeMpiGroup();

}  // namespace ct
