// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: MPI for the lifetime of a command.
#include "scheduler/mpi_session.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "core/common/errors.h"

namespace topomorph::scheduler {
namespace {

/// Waits for a non-blocking collective by testing it every millisecond, or with sleeps growing to
/// `max_sleep` when the caller does not need a prompt return: the blocking collectives of Open MPI
/// poll without sleeping, so a rank that arrives early (a worker while rank 0 opens the store, or
/// drains its last batches, or consolidates) would take a core from the ranks still working.
void wait_gently(MPI_Request& request, std::chrono::milliseconds max_sleep = std::chrono::milliseconds(1)) {
  auto sleep = std::chrono::milliseconds(1);
  for (int done = 0; MPI_Test(&request, &done, MPI_STATUS_IGNORE) == MPI_SUCCESS && done == 0;) {
    std::this_thread::sleep_for(sleep);
    sleep = std::min(2 * sleep, max_sleep);
  }
}

}  // namespace

bool MpiSession::launched_by_mpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(var) != nullptr) return true;
  return false;
}

MpiSession::MpiSession() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized == 0 && !launched_by_mpi()) return;
  if (initialized == 0) {
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) throw Error("MPI_Init_thread failed");
    if (provided < MPI_THREAD_FUNNELED) throw Error("the MPI library does not provide MPI_THREAD_FUNNELED");
  }
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node = MPI_COMM_NULL;
  if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node) == MPI_SUCCESS &&
      node != MPI_COMM_NULL) {
    MPI_Comm_size(node, &node_size_);
    MPI_Comm_free(&node);
  }
}

MpiSession::~MpiSession() {
  if (!active_) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized != 0) return;
  // A rank done before the others (a worker while rank 0 consolidates) waits here on a gently
  // tested barrier: in MPI_Finalize it would keep polling the network on a core rank 0's
  // consolidation threads use. Its sleeps grow to 20 ms (a consolidation takes seconds; 1 ms
  // sleeps woke the worker 1,000 times a second): its exit may come up to 20 ms late.
  MPI_Request barrier = MPI_REQUEST_NULL;
  if (MPI_Ibarrier(MPI_COMM_WORLD, &barrier) == MPI_SUCCESS) wait_gently(barrier, std::chrono::milliseconds(20));
  MPI_Finalize();
}

int MpiSession::broadcast(int value) const {
  if (!active_) return value;
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Ibcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD, &request);
  wait_gently(request);
  return value;
}

bool MpiSession::all(bool ok) const {
  if (!active_) return ok;
  int mine = ok ? 1 : 0, every = 0;
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Iallreduce(&mine, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
  wait_gently(request);
  return every == 1;
}

std::vector<double> MpiSession::gather(double value) const {
  if (!active_) return {value};
  std::vector<double> all(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Igather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD, &request);
  wait_gently(request);
  return all;
}

void MpiSession::abort(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

}  // namespace topomorph::scheduler
