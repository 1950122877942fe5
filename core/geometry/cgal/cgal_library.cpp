// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: facts about CGAL. Only the light version header is included here.
#include "core/geometry/cgal/cgal_library.h"

#include <CGAL/version.h>

namespace topomorph {

std::string cgal_version() { return CGAL_VERSION_STR; }

}  // namespace topomorph
