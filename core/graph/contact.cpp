// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/graph/contact.h"

namespace topomorph {
const char* to_string(ContactKind kind) { return kind == ContactKind::Point ? "point" : "line"; }
}  // namespace topomorph
