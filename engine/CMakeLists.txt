# SPDX-License-Identifier: GPL-3.0-or-later
# engine: the CLI (and later the gRPC server); glue only, no algorithms.
add_library(topomorph_engine STATIC
  cli/allpairs_command.cpp cli/bench_allpairs_command.cpp cli/store_command.cpp
  cli/bench_correspond_command.cpp
  cli/bench_ingest_command.cpp
  cli/command.cpp
  cli/convert_command.cpp
  cli/correspond_command.cpp cli/correspondence_runs.cpp cli/evaluate_command.cpp
  cli/exit_codes.cpp
  cli/geotopo_flags.cpp
  cli/generate_command.cpp
  cli/info_command.cpp
  cli/ingest_command.cpp
  cli/validate_command.cpp
  cli/version.cpp)
target_compile_definitions(topomorph_engine PRIVATE TOPOMORPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(topomorph_engine
  PUBLIC topomorph::scheduler topomorph::storage topomorph::proto CLI11::CLI11 spdlog::spdlog fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml)

add_executable(topomorph main.cpp)
target_link_libraries(topomorph PRIVATE topomorph_engine)
