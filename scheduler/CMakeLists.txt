# SPDX-License-Identifier: GPL-3.0-or-later
# scheduler: sharding, oneTBB inside a rank, MPI across ranks, checkpoints and progress.
add_library(topomorph_scheduler STATIC
  commit_writer.cpp
  interrupt.cpp
  local_executor.cpp
  mpi_session.cpp
  progress.cpp
  runtime_versions.cpp
  shard_plan.cpp
  task_dispatcher.cpp
  task_outcome.cpp)
add_library(topomorph::scheduler ALIAS topomorph_scheduler)
target_link_libraries(topomorph_scheduler
  PUBLIC topomorph::workers topomorph::storage
  PRIVATE TBB::tbb MPI::MPI_CXX spdlog::spdlog fmt::fmt)
