# SPDX-License-Identifier: GPL-3.0-or-later
# scheduler: sharding, oneTBB inside a rank, MPI across ranks, checkpoints and progress.
add_library(topomorph_scheduler STATIC local_executor.cpp runtime_versions.cpp)
add_library(topomorph::scheduler ALIAS topomorph_scheduler)
target_link_libraries(topomorph_scheduler
  PUBLIC topomorph::workers topomorph::storage
  PRIVATE TBB::tbb MPI::MPI_CXX)
target_sources(topomorph_scheduler PRIVATE shard_plan.cpp pair_codec.cpp pair_result.cpp progress.cpp interrupt.cpp mpi_session.cpp mpi_dispatcher.cpp)  # issue 5
target_link_libraries(topomorph_scheduler PRIVATE spdlog::spdlog fmt::fmt)
