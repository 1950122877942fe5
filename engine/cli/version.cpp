// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the version text.
#include "engine/cli/version.h"

#include <fmt/format.h>
#include <google/protobuf/stubs/common.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/version.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "core/geometry/cgal/cgal_library.h"
#include "scheduler/runtime_versions.h"
#include "storage/hdf5_library.h"

namespace topomorph::engine {

std::string version_text() {
  std::string out = fmt::format("topomorph {}\n", TOPOMORPH_VERSION);
  auto line = [&out](const char* name, const std::string& version) { out += fmt::format("  {:<14} {}\n", name, version); };
  line("Eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION));
  line("oneTBB", scheduler::tbb_version());
  line("CGAL", cgal_version());
  line("HDF5", storage::hdf5_version());
  line("MPI", scheduler::mpi_library_version());
  line("gRPC", grpc::Version());
  line("protobuf", google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION));
  line("spdlog", fmt::format("{}.{}.{}", SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH));
  line("fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100));
  line("CLI11", CLI11_VERSION);
  line("nlohmann-json",
       fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH));
  line("pugixml", fmt::format("{}.{}", PUGIXML_VERSION / 1000, PUGIXML_VERSION % 1000 / 10));
  return out;
}

}  // namespace topomorph::engine
