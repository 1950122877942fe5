// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph query ADDRESS status|shapes|shape|distance|row|nearest|correspondence|
// inbetween|blend-paths` — a command-line client of `topomorph serve` (its `nearest` prints what
// `store nearest` prints with the same --distance; `inbetween` writes a live or stored in-between
// as a graph or a mesh).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/errors.h"
#include "engine/cli/exit_codes.h"
#include "engine/service/client_channel.h"
#include "engine/service/secret_file.h"
#include "engine/service/service_commands.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/native_graph.h"
#include "storage/shape_io.h"
#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph::engine {
namespace {

struct QueryOptions {
  std::string address;
  std::string token_file;
  std::string tls_ca;
  double timeout_seconds = 10.0;
  std::string a, b;
  std::size_t k = 3;
  std::uint32_t offset = 0, limit = 0;
  std::string distance = "covered";
  std::optional<double> uncovered_weight;
  std::optional<double> t;
  std::optional<std::uint32_t> path, index;
  std::string out;
};

/// sysexits codes the server's answers map to beyond exit_codes.h.
constexpr int kExitUnavailable = 69;   ///< EX_UNAVAILABLE: server unreachable or deadline passed
constexpr int kExitNoPermission = 77;  ///< EX_NOPERM: UNAUTHENTICATED

int exit_code_for(const grpc::Status& status) {
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
      return kExitUsage;
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::FAILED_PRECONDITION:
      return kExitDataError;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return kExitNoPermission;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return kExitUnavailable;
    case grpc::StatusCode::DATA_LOSS:
      return kExitIoError;
    default:
      return kExitSoftware;
  }
}

const char* code_name(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    default:
      return "ERROR";
  }
}

/// One connection and the call settings of every request of this process.
class Client {
 public:
  explicit Client(const QueryOptions& o) {
    if (!o.token_file.empty()) options_.token = read_secret_file(o.token_file, "--token-file");
    if (!o.tls_ca.empty()) options_.tls_ca_pem = storage::read_file(o.tls_ca);
    options_.timeout = std::chrono::milliseconds(static_cast<long>(o.timeout_seconds * 1000));
    stub_ = v1::QueryService::NewStub(connect_channel(o.address, options_));
  }

  /// Runs one call; on failure logs the status and returns the exit code (0 on success).
  template <class Request, class Response, class Method>
  int call(const char* rpc, Method method, const Request& request, Response& response) {
    grpc::ClientContext context;
    prepare_call(context, options_);
    const grpc::Status status = ((*stub_).*method)(&context, request, &response);
    if (status.ok()) return kExitOk;
    spdlog::error("{}: {}: {}", rpc, code_name(status.error_code()), status.error_message());
    return exit_code_for(status);
  }

  /// Reads a GetMesh stream whole; on failure logs the status and returns the exit code.
  int mesh(const v1::GetMeshRequest& request, std::string& bytes) {
    grpc::ClientContext context;
    prepare_call(context, options_);
    auto reader = stub_->GetMesh(&context, request);
    v1::MeshChunk chunk;
    std::uint64_t total = 0;
    bool first = true;
    while (reader->Read(&chunk)) {
      if (chunk.offset() != bytes.size() || (!first && chunk.total_bytes() != total)) {
        context.TryCancel();
        (void)reader->Finish();
        spdlog::error("GetMesh: chunk at offset {} after {} bytes (of {}): the stream is out of order", chunk.offset(),
                      bytes.size(), total);
        return kExitSoftware;
      }
      first = false;
      total = chunk.total_bytes();
      bytes += chunk.data();
    }
    const grpc::Status status = reader->Finish();
    if (!status.ok()) {
      spdlog::error("GetMesh: {}: {}", code_name(status.error_code()), status.error_message());
      return exit_code_for(status);
    }
    if (bytes.size() != total) {
      spdlog::error("GetMesh: {} bytes arrived of {}", bytes.size(), total);
      return kExitSoftware;
    }
    return kExitOk;
  }

 private:
  ClientOptions options_;
  std::unique_ptr<v1::QueryService::Stub> stub_;
};

void select(const std::string& name, v1::ShapeSelector* out) { out->set_name(name); }

nlohmann::json number(double d) { return std::isnan(d) ? nlohmann::json(nullptr) : nlohmann::json(d); }

const char* state_name(v1::PairState s) {
  switch (s) {
    case v1::PAIR_STATE_COMPUTED:
      return "computed";
    case v1::PAIR_STATE_FAILED:
      return "failed";
    case v1::PAIR_STATE_PENDING:
      return "pending";
    default:
      return "unknown";
  }
}

int run_status(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::StoreStatus s;
  if (const int rc = client.call("GetStoreStatus", &v1::QueryService::Stub::GetStoreStatus, v1::GetStoreStatusRequest{}, s))
    return rc;
  if (global.json) {
    std::cout << nlohmann::json{{"run_kind", s.run_kind()},
                                {"method", s.method()},
                                {"seed", s.seed()},
                                {"collection_fingerprint", s.collection_fingerprint()},
                                {"shapes", s.shape_count()},
                                {"pairs_total", s.pairs_total()},
                                {"pairs_committed", s.pairs_committed()},
                                {"pairs_failed", s.pairs_failed()},
                                {"still_writing", s.still_writing()},
                                {"complete", s.complete()},
                                {"consolidated", s.consolidated()},
                                {"schema_version", s.schema_version()},
                                {"server_version", s.server_version()}}
                     .dump(2)
              << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} run: {} shapes, method {}, seed {}, fingerprint {}\n", s.run_kind(), s.shape_count(), s.method(),
                           s.seed(), s.collection_fingerprint());
  std::cout << fmt::format("  committed: {} of {} pairs{}; {} failed\n", s.pairs_committed(), s.pairs_total(),
                           s.complete() ? " (complete)" : " (still writing or resumable)", s.pairs_failed());
  std::cout << fmt::format("  server: topomorph {}, schema v{}\n", s.server_version(), s.schema_version());
  return kExitOk;
}

int run_shapes(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::ListShapesRequest request;
  request.set_offset(o.offset);
  request.set_limit(o.limit);
  v1::ShapeList list;
  if (const int rc = client.call("ListShapes", &v1::QueryService::Stub::ListShapes, request, list)) return rc;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : list.shapes()) {
    if (global.json)
      out.push_back({{"id", s.id()}, {"name", s.name()}, {"parts", s.part_count()}});
    else
      std::cout << fmt::format("{:>6}  {:<24} {} parts\n", s.id(), s.name(), s.part_count());
  }
  if (global.json) std::cout << out.dump(2) << "\n";
  return kExitOk;
}

int run_shape(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::GetShapeRequest request;
  select(o.a, request.mutable_shape());
  v1::Shape shape;
  if (const int rc = client.call("GetShape", &v1::QueryService::Stub::GetShape, request, shape)) return rc;
  // The native graph text is the data: printed as is (also with --json, where it is JSON already).
  (void)global;
  std::cout << shape.graph_json() << "\n";
  return kExitOk;
}

int run_distance(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::GetDistanceRequest request;
  select(o.a, request.mutable_a());
  select(o.b, request.mutable_b());
  v1::Distance d;
  if (const int rc = client.call("GetDistance", &v1::QueryService::Stub::GetDistance, request, d)) return rc;
  if (global.json)
    std::cout
        << nlohmann::json{{"a", o.a}, {"b", o.b}, {"state", state_name(d.state())}, {"distance", number(d.distance())}}.dump(2)
        << "\n";
  else if (d.state() == v1::PAIR_STATE_COMPUTED)
    std::cout << fmt::format("{} {} {:.6f}\n", o.a, o.b, d.distance());
  else
    std::cout << fmt::format("{} {} {}\n", o.a, o.b, state_name(d.state()));
  return kExitOk;
}

int run_row(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::GetDistanceRowRequest request;
  select(o.a, request.mutable_shape());
  v1::DistanceRow row;
  if (const int rc = client.call("GetDistanceRow", &v1::QueryService::Stub::GetDistanceRow, request, row)) return rc;
  nlohmann::json out = nlohmann::json::array();
  for (double d : row.distances()) {
    if (global.json)
      out.push_back(number(d));
    else
      std::cout << (std::isnan(d) ? std::string("nan") : fmt::format("{:.6f}", d)) << "\n";
  }
  if (global.json) std::cout << out.dump(2) << "\n";
  return kExitOk;
}

int run_nearest(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::NearestRequest request;
  select(o.a, request.mutable_shape());
  request.set_k(static_cast<std::uint32_t>(o.k));
  request.set_distance(o.distance == "energy"        ? v1::DISTANCE_KIND_ENERGY
                       : o.distance == "mean-energy" ? v1::DISTANCE_KIND_MEAN_ENERGY
                                                     : v1::DISTANCE_KIND_COVERED);
  if (o.uncovered_weight) request.set_uncovered_weight(*o.uncovered_weight);
  v1::NearestShapes answer;
  if (const int rc = client.call("Nearest", &v1::QueryService::Stub::Nearest, request, answer)) return rc;
  // The same text and JSON as `topomorph store nearest RESULTS SHAPE -k K` with the same --distance.
  if (global.json) {
    nlohmann::json row{{"shape", answer.shape().name()}, {"nearest", nlohmann::json::array()}};
    for (const auto& nb : answer.neighbours())
      row["nearest"].push_back({{"shape", nb.shape().name()}, {"distance", nb.distance()}});
    std::cout << nlohmann::json::array({row}).dump(2) << "\n";
  } else {
    std::string line = fmt::format("{:<24}", answer.shape().name());
    for (const auto& nb : answer.neighbours()) line += fmt::format("  {} ({:.4f})", nb.shape().name(), nb.distance());
    std::cout << line << "\n";
  }
  return kExitOk;
}

const char* kind_name(v1::MatchKind k) {
  switch (k) {
    case v1::MATCH_KIND_ONE_TO_ONE:
      return "one-to-one";
    case v1::MATCH_KIND_SPLIT:
      return "split";
    case v1::MATCH_KIND_MERGE:
      return "merge";
    case v1::MATCH_KIND_MANY_TO_MANY:
      return "many-to-many";
    case v1::MATCH_KIND_TO_NOTHING:
      return "to-nothing";
    default:
      return "unknown";
  }
}

const char* origin_name(v1::MatchOrigin k) {
  switch (k) {
    case v1::MATCH_ORIGIN_SEARCH:
      return "search";
    case v1::MATCH_ORIGIN_COVERAGE:
      return "coverage";
    case v1::MATCH_ORIGIN_EXPANSION:
      return "expansion";
    case v1::MATCH_ORIGIN_GIVEN:
      return "given";
    default:
      return "unknown";
  }
}

const char* split_name(v1::SplitForm k) {
  switch (k) {
    case v1::SPLIT_FORM_CLONE:
      return "clone";
    case v1::SPLIT_FORM_CUT:
      return "cut";
    default:
      return "none";
  }
}

std::string part_list(const google::protobuf::RepeatedPtrField<v1::PartRef>& parts) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ",") + (p.name().empty() ? std::to_string(p.id()) : p.name());
  return out.empty() ? "-" : out;
}

int run_correspondence(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::GetCorrespondenceRequest request;
  select(o.a, request.mutable_a());
  select(o.b, request.mutable_b());
  v1::Correspondence c;
  if (const int rc = client.call("GetCorrespondence", &v1::QueryService::Stub::GetCorrespondence, request, c)) return rc;
  const auto ids = [](const google::protobuf::RepeatedPtrField<v1::PartRef>& parts) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : parts) out.push_back(p.id());
    return out;
  };
  if (global.json) {
    nlohmann::json j{{"source", c.source().name()}, {"target", c.target().name()}, {"state", state_name(c.state())}};
    if (c.state() == v1::PAIR_STATE_FAILED) j["error"] = c.error();
    if (c.state() == v1::PAIR_STATE_COMPUTED) {
      const auto& e = c.energies();
      j["direction"] = c.direction() == v1::DIRECTION_SOURCE_TO_TARGET ? "source-to-target" : "target-to-source";
      j["energies"] = {{"total", e.total()},
                       {"source_to_target", number(e.source_to_target())},
                       {"target_to_source", number(e.target_to_source())},
                       {"deformation", number(e.deformation())},
                       {"connectivity", number(e.connectivity())},
                       {"split", number(e.split())}};
      j["matches"] = nlohmann::json::array();
      for (const auto& m : c.matches()) {
        nlohmann::json jm{{"source_parts", ids(m.source_parts())}, {"target_parts", ids(m.target_parts())},
                          {"kind", kind_name(m.kind())},           {"origin", origin_name(m.origin())},
                          {"split", split_name(m.split())},        {"pieces", nlohmann::json::array()}};
        for (const auto& p : m.pieces())
          jm["pieces"].push_back({{"part", p.part()}, {"on_source", p.on_source()}, {"piece", p.piece()}});
        j["matches"].push_back(jm);
      }
      j["unmatched_source"] = ids(c.unmatched_source());
      j["unmatched_target"] = ids(c.unmatched_target());
    }
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} -> {}: {}", c.source().name(), c.target().name(), state_name(c.state()));
  if (c.state() == v1::PAIR_STATE_FAILED) std::cout << " (" << c.error() << ")";
  std::cout << "\n";
  if (c.state() != v1::PAIR_STATE_COMPUTED) return kExitOk;
  const auto& e = c.energies();
  std::cout << fmt::format("  distance {:.6f} ({} won); Ed {:.4f} Ec {:.4f} Es {:.4f}\n", e.total(),
                           c.direction() == v1::DIRECTION_SOURCE_TO_TARGET ? "source->target" : "target->source", e.deformation(),
                           e.connectivity(), e.split());
  for (const auto& m : c.matches())
    std::cout << fmt::format("  {} -> {}  [{}, {}{}]\n", part_list(m.source_parts()), part_list(m.target_parts()),
                             kind_name(m.kind()), origin_name(m.origin()),
                             m.split() == v1::SPLIT_FORM_NONE ? "" : std::string(", ") + split_name(m.split()));
  if (c.unmatched_source_size() > 0) std::cout << "  unmatched in source: " << part_list(c.unmatched_source()) << "\n";
  if (c.unmatched_target_size() > 0) std::cout << "  unmatched in target: " << part_list(c.unmatched_target()) << "\n";
  return kExitOk;
}

nlohmann::json deviations_json(const google::protobuf::RepeatedPtrField<v1::FilterDeviation>& deviations) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& d : deviations) out[d.filter()] = d.deviation();
  return out;
}

int run_inbetween(const QueryOptions& o, const GlobalOptions& global) {
  const std::string ext = std::filesystem::path(o.out).extension().string();
  if (!o.out.empty() && ext != ".json" && ext != ".xml" && ext != ".obj" && ext != ".ply")
    throw InvalidInput("--out " + o.out + ": must end in .json or .xml (graph), .obj or .ply (mesh)");
  Client client(o);
  const bool stored = o.path.has_value();
  v1::GetInBetweenRequest stored_request;
  v1::LiveInBetweenRequest live_request;
  if (stored) {
    select(o.a, stored_request.mutable_a());
    select(o.b, stored_request.mutable_b());
    stored_request.set_path(*o.path);
    stored_request.set_index(o.index.value_or(0));
  } else {
    select(o.a, live_request.mutable_a());
    select(o.b, live_request.mutable_b());
    live_request.set_t(o.t.value_or(0.5));
  }
  if (ext == ".obj" || ext == ".ply") {
    v1::GetMeshRequest request;
    if (stored)
      *request.mutable_stored() = stored_request;
    else
      *request.mutable_live() = live_request;
    request.set_format(ext == ".obj" ? v1::MESH_FORMAT_OBJ : v1::MESH_FORMAT_PLY);
    std::string bytes;
    if (const int rc = client.mesh(request, bytes)) return rc;
    storage::write_file_atomically(o.out, bytes);
    if (global.json)
      std::cout << nlohmann::json{{"mesh", o.out}, {"bytes", bytes.size()}}.dump(2) << "\n";
    else
      std::cout << fmt::format("{}: mesh of the in-between ({} bytes)\n", o.out, bytes.size());
    return kExitOk;
  }
  v1::InBetween ib;
  const int rc = stored ? client.call("GetInBetween", &v1::QueryService::Stub::GetInBetween, stored_request, ib)
                        : client.call("LiveInBetween", &v1::QueryService::Stub::LiveInBetween, live_request, ib);
  if (rc) return rc;
  if (o.out.empty()) {
    // The graph is the data: printed as native JSON (also with --json).
    std::cout << ib.graph_json() << "\n";
    return kExitOk;
  }
  storage::write_shape(storage::parse_native_graph(ib.graph_json(), "in-between"), o.out);
  if (global.json) {
    std::cout << nlohmann::json{{"graph", o.out},
                                {"source", ib.source().name()},
                                {"target", ib.target().name()},
                                {"t", ib.t()},
                                {"parts", ib.part_count()},
                                {"plausible", ib.plausible()},
                                {"deviations", deviations_json(ib.deviations())}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << fmt::format("{}: in-between of {} -> {} at t = {} ({} parts), {}\n", o.out, ib.source().name(),
                             ib.target().name(), ib.t(), ib.part_count(), ib.plausible() ? "plausible" : "rejected by a filter");
  }
  return kExitOk;
}

int run_blend_paths(const QueryOptions& o, const GlobalOptions& global) {
  Client client(o);
  v1::ListBlendPathsRequest request;
  select(o.a, request.mutable_a());
  select(o.b, request.mutable_b());
  v1::BlendPaths paths;
  if (const int rc = client.call("ListBlendPaths", &v1::QueryService::Stub::ListBlendPaths, request, paths)) return rc;
  if (global.json) {
    nlohmann::json out{{"source", paths.source().name()}, {"target", paths.target().name()}, {"paths", nlohmann::json::array()}};
    for (const auto& p : paths.paths())
      out["paths"].push_back({{"path", p.index()},
                              {"score", p.score()},
                              {"inbetweens", p.inbetween_count()},
                              {"deviations", deviations_json(p.deviations())}});
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} -> {}: {} path(s), best first\n", paths.source().name(), paths.target().name(),
                           paths.paths_size());
  for (const auto& p : paths.paths()) {
    std::string line = fmt::format("  path {:>3}  score {:.4f}  {} in-between(s)", p.index(), p.score(), p.inbetween_count());
    for (const auto& d : p.deviations()) line += fmt::format("  {} {:.4g}", d.filter(), d.deviation());
    std::cout << line << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_query_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<QueryOptions>();
  CLI::App* query = app.add_subcommand("query", "Ask a running `topomorph serve` (gRPC client)");
  query->add_option("address", o->address, "Server address, host:port or unix:PATH")->required();
  query->add_option("--token-file", o->token_file, "File holding the server's bearer token")->check(CLI::ExistingFile);
  query->add_option("--tls-ca", o->tls_ca, "PEM of the CA that signed the server's certificate (connect with TLS)")
      ->check(CLI::ExistingFile);
  query->add_option("--timeout", o->timeout_seconds, "Deadline of the call, seconds")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  query->require_subcommand(1);
  query->footer(examples({"topomorph query 127.0.0.1:50051 nearest chair_01 -k 5", "topomorph query 127.0.0.1:50051 status",
                          "topomorph --json query 127.0.0.1:50051 correspondence chair_01 chair_02",
                          "topomorph query 127.0.0.1:50051 inbetween chair_01 chair_02 --t 0.5 --out mid.json"}));

  const auto add = [&](const char* name, const char* help, int (*run)(const QueryOptions&, const GlobalOptions&)) {
    CLI::App* sub = query->add_subcommand(name, help);
    sub->fallthrough();
    sub->callback([o, &global, &action, run] { action = [o, &global, run] { return run(*o, global); }; });
    return sub;
  };
  add("status", "The store's run: pairs committed of total, still writing", run_status);
  add("shapes", "The store's shapes (id, name, parts)", run_shapes)->add_option("--offset", o->offset, "First shape id");
  query->get_subcommand("shapes")->add_option("--limit", o->limit, "At most this many (0 = all)");
  add("shape", "One shape's native graph JSON", run_shape)->add_option("shape", o->a, "Shape name")->required();
  CLI::App* distance = add("distance", "The distance of a pair", run_distance);
  distance->add_option("a", o->a, "Shape name")->required();
  distance->add_option("b", o->b, "Shape name")->required();
  add("row", "A shape's distances to every shape, by shape id", run_row)->add_option("shape", o->a, "Shape name")->required();
  CLI::App* nearest =
      add("nearest", "A shape's k nearest shapes by a collection distance (the same answer as `store nearest`)", run_nearest);
  nearest->add_option("shape", o->a, "Shape name")->required();
  nearest->add_option("-k", o->k, "Neighbours")->check(CLI::PositiveNumber)->capture_default_str();
  nearest
      ->add_option("--distance", o->distance,
                   "covered (mean directed energy + λ × mean uncovered share), mean-energy, or energy (the stored distance)")
      ->check(CLI::IsMember({"energy", "mean-energy", "covered"}))
      ->capture_default_str();
  nearest->add_option("--uncovered-weight", o->uncovered_weight, "λ of the covered distance (the server's default: 0.5)")
      ->check(CLI::NonNegativeNumber);
  nearest->footer(examples({"topomorph query 127.0.0.1:50051 nearest chair_01 -k 5",
                            "topomorph query 127.0.0.1:50051 nearest chair_01 --distance energy"}));
  CLI::App* corr = add("correspondence", "The part correspondence of a pair, oriented a -> b", run_correspondence);
  corr->add_option("a", o->a, "Source shape name")->required();
  corr->add_option("b", o->b, "Target shape name")->required();
  CLI::App* ib = add("inbetween",
                     "A live in-between of a pair at --t (default schedule), or a stored one (--path, --index), "
                     "as a graph (.json, .xml) or a mesh (.obj, .ply)",
                     run_inbetween);
  ib->add_option("a", o->a, "Source shape name")->required();
  ib->add_option("b", o->b, "Target shape name")->required();
  CLI::Option* t =
      ib->add_option("--t", o->t, "Blend time in [0, 1] of a live in-between (default 0.5)")->check(CLI::Range(0.0, 1.0));
  CLI::Option* path = ib->add_option("--path", o->path, "A stored in-between: its path (`query blend-paths`)")->excludes(t);
  ib->add_option("--index", o->index, "A stored in-between: its index along the path")->needs(path)->excludes(t);
  path->needs(ib->get_option("--index"));
  ib->add_option("--out", o->out, "Write it here: .json or .xml (graph), .obj or .ply (mesh); default: graph JSON on stdout");
  ib->footer(examples({"topomorph query 127.0.0.1:50051 inbetween chair_01 chair_02 --t 0.5 --out mid.json",
                       "topomorph query 127.0.0.1:50051 inbetween chair_01 chair_02 --t 0.3 --out mid.obj",
                       "topomorph query 127.0.0.1:50051 inbetween chair_01 chair_02 --path 0 --index 4 --out stored.xml"}));
  CLI::App* bp = add("blend-paths", "The stored blend paths of a pair, best first (scores, filter deviations)", run_blend_paths);
  bp->add_option("a", o->a, "Source shape name")->required();
  bp->add_option("b", o->b, "Target shape name")->required();
  bp->footer(examples({"topomorph query 127.0.0.1:50051 blend-paths chair_01 chair_02"}));
}

}  // namespace topomorph::engine
