// The build without MPI: no MPI group.
#include <stdexcept>

#include "dist/mpi_group.h"

namespace ct {

bool mpiAvailable() { return false; }

std::unique_ptr<ProcessGroup> makeMpiGroup() { throw std::logic_error("conetrace was built without MPI"); }

}  // namespace ct
