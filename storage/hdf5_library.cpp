// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: facts about the linked HDF5 library.
#include "storage/hdf5_library.h"

#include <hdf5.h>

namespace topomorph::storage {

std::string hdf5_version() {
  unsigned major = 0, minor = 0, release = 0;
  H5dont_atexit();  // as hdf5_file.cpp: no exit-time teardown (a no-op once the library is up)
  H5get_libversion(&major, &minor, &release);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

}  // namespace topomorph::storage
