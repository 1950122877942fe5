// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: versions of the parallel runtimes.
#include "scheduler/runtime_versions.h"

#include <mpi.h>
#include <oneapi/tbb/version.h>

namespace topomorph::scheduler {

std::string tbb_version() { return TBB_runtime_version(); }

std::string mpi_library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string version(text, static_cast<std::size_t>(length));
  // Open MPI prints a multi-part line; keep the first clause.
  if (const auto comma = version.find(','); comma != std::string::npos) version.resize(comma);
  return version;
}

}  // namespace topomorph::scheduler
