// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the canonical text of a CorrespondenceParameters — the matcher parameters a result
// store records in its manifest, so a resumed run never mixes two parameter sets.
#pragma once

#include <string>

#include "workers/correspondence_task.h"

namespace topomorph::workers {

/// Every field of `parameters` (method, seed, every BaselineOptions and GeoTopoOptions field, nested
/// ones too), one `key=value` line each, each ending in '\n', sorted by key (bytewise). Keys are
/// the C++ field paths (`geotopo.search.local_width`, `baseline.reflection.angle_steps`); values:
/// `true`/`false`, decimal integers, doubles in the shortest text that reads back to the same
/// double (std::to_chars), enums as snake_case names (`geotopo.energy_form=code`). Both matchers'
/// options are always described, whichever `method` is chosen.
/// Stable: the same parameters give the same bytes on every machine and run; any one field changed
/// changes the text. A key added after stores were written without it is left out while it has the
/// value that reproduces their behaviour (its "off"), so those stores resume with that value. A field added to either options
/// struct must be added here (a test in tests/workers/correspondence_parameters_test.cpp fails until it is).
[[nodiscard]] std::string describe_parameters(const CorrespondenceParameters& parameters);

}  // namespace topomorph::workers
