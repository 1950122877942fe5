// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: versions of the parallel runtimes this build links (for --version and run metadata).
#pragma once

#include <string>

namespace topomorph::scheduler {

[[nodiscard]] std::string tbb_version();
/// The MPI library's own version line (callable before MPI_Init).
[[nodiscard]] std::string mpi_library_version();

}  // namespace topomorph::scheduler
