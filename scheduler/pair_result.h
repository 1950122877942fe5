// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a worker's correspondence record in the result store's terms.
#pragma once

#include "storage/result_store.h"
#include "workers/correspondence_task.h"

namespace topomorph::scheduler {

/// Expands matches into part pair rows (k × m rows per match, with its kind; an empty side gives
/// rows with kNoPart) and unmatched parts into side-tagged rows. \pre record.source < record.target
[[nodiscard]] storage::PairResult to_pair_result(const workers::CorrespondenceRecord& record);

}  // namespace topomorph::scheduler
