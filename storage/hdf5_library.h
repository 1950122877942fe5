// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: facts about the HDF5 library this build links (the result store uses it).
#pragma once

#include <string>

namespace topomorph::storage {

/// "major.minor.release" of the HDF5 library loaded at run time.
[[nodiscard]] std::string hdf5_version();

}  // namespace topomorph::storage
