// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: MPI for the lifetime of a command, only when the process was launched by mpirun/srun.
// A plain run never touches MPI (no mpirun needed, no singleton start-up cost).
#pragma once

#include <vector>

namespace topomorph::scheduler {

/// Initializes MPI with MPI_THREAD_FUNNELED (only the main thread calls MPI; oneTBB threads only
/// compute, ECOSYSTEM-NOTES 2.5) when a launcher's environment is present, and finalizes it on
/// destruction. Thread-safety: construct, use and destroy on the main thread only.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  /// True when this process is one rank of an MPI job (even a job of one rank).
  [[nodiscard]] bool is_active() const { return active_; }
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool is_master() const { return rank_ == 0; }
  /// Ranks of the job on this rank's node, this one included (MPI_COMM_TYPE_SHARED; 1 in a plain
  /// run): what rank 0 may use for work after the others are done (consolidation).
  [[nodiscard]] int node_size() const { return node_size_; }

  /// Rank 0 sends `value`, every rank returns it (collective; plain runs return it unchanged).
  [[nodiscard]] int broadcast(int value) const;
  /// Logical AND of every rank's `ok` (collective; plain runs return `ok`).
  [[nodiscard]] bool all(bool ok) const;
  /// Every rank's value, on rank 0 (others get an empty list). Collective.
  [[nodiscard]] std::vector<double> gather(double value) const;
  /// Ends the whole job with `code` (one failed rank ends an Open MPI 4.1 job anyway).
  [[noreturn]] void abort(int code) const;

  /// True when the environment says a launcher (mpirun, srun with PMI) started this process.
  [[nodiscard]] static bool launched_by_mpi();

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
  int node_size_ = 1;
};

}  // namespace topomorph::scheduler
