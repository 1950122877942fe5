# SPDX-License-Identifier: GPL-3.0-or-later
# engine: the CLI (and later the gRPC server); glue only, no algorithms.
add_library(topomorph_engine STATIC
  cli/allpairs_command.cpp cli/bench_allpairs_command.cpp cli/store_command.cpp
  cli/analysis_run.cpp cli/analysis_scale.cpp cli/analyze_command.cpp cli/bench_analyze_command.cpp
  cli/store_distances.cpp
  cli/bench_blend_command.cpp cli/blend_bench.cpp cli/blend_command.cpp
  cli/blend_run.cpp cli/blends_command.cpp cli/bench_blends_command.cpp
  cli/bench_launch.cpp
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
  cli/render_command.cpp cli/bench_render_command.cpp cli/picture_sources.cpp cli/report_command.cpp
  cli/mesh_command.cpp cli/transfer_command.cpp
  cli/validate_command.cpp
  cli/version.cpp
  service/client_channel.cpp service/query_command.cpp service/query_server.cpp service/query_service.cpp
  service/secret_file.cpp service/serve_command.cpp service/bench_serve_command.cpp
  service/blend_runs.cpp service/live_blends.cpp service/grpc_runtime.cpp
  service/fifo_gate.cpp)
target_compile_definitions(topomorph_engine PRIVATE TOPOMORPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(topomorph_engine
  PUBLIC topomorph::scheduler topomorph::storage topomorph::proto CLI11::CLI11 spdlog::spdlog fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml gRPC::grpc++_reflection absl::synchronization)

add_executable(topomorph main.cpp)
target_link_libraries(topomorph PRIVATE topomorph_engine)
