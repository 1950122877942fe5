// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench serve RESULTS` — latency (p50 / p99) and throughput of the query
// service on loopback: GetDistance, Nearest-k and GetCorrespondence at 1, 8 and 32 concurrent
// clients, each client a thread with its own connection issuing blocking calls back to back on
// pairs drawn from a seeded generator. The server runs in this process unless --address is given.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "engine/cli/exit_codes.h"
#include "engine/service/client_channel.h"
#include "engine/service/query_server.h"
#include "engine/service/secret_file.h"
#include "engine/service/service_commands.h"
#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph::engine {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchServeOptions {
  std::string results;
  std::string address;  ///< empty = an in-process server on 127.0.0.1:0
  std::string token_file;
  std::vector<std::size_t> clients{1, 8, 32};
  double seconds = 2.0;
  std::uint32_t k = 5;
  std::uint64_t seed = 2026;
  std::vector<std::string> rpcs{"GetDistance", "Nearest", "GetCorrespondence"};
};

struct Figures {
  std::string rpc;
  std::size_t clients = 0;
  std::uint64_t calls = 0;
  std::uint64_t errors = 0;
  double seconds = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
  [[nodiscard]] double rate() const { return seconds > 0 ? static_cast<double>(calls) / seconds : 0.0; }
};

/// One call of `rpc` on a pair drawn from `rng`; returns whether it succeeded.
bool one_call(v1::QueryService::Stub& stub, const ClientOptions& client, const std::string& rpc, std::uint32_t n, std::uint32_t k,
              Rng& rng) {
  const auto a = static_cast<std::uint32_t>(rng.next() % n);
  auto b = static_cast<std::uint32_t>(rng.next() % (n - 1));
  if (b >= a) ++b;
  grpc::ClientContext context;
  prepare_call(context, client);
  if (rpc == "GetDistance") {
    v1::GetDistanceRequest request;
    request.mutable_a()->set_id(a);
    request.mutable_b()->set_id(b);
    v1::Distance response;
    return stub.GetDistance(&context, request, &response).ok();
  }
  if (rpc == "Nearest") {
    v1::NearestRequest request;
    request.mutable_shape()->set_id(a);
    request.set_k(k);
    v1::NearestShapes response;
    return stub.Nearest(&context, request, &response).ok();
  }
  v1::GetCorrespondenceRequest request;
  request.mutable_a()->set_id(a);
  request.mutable_b()->set_id(b);
  v1::Correspondence response;
  return stub.GetCorrespondence(&context, request, &response).ok();
}

Figures measure(const std::string& address, const ClientOptions& client, const std::string& rpc, std::size_t clients,
                std::uint32_t n, const BenchServeOptions& o) {
  std::vector<std::vector<double>> latencies(clients);
  std::vector<std::uint64_t> errors(clients, 0);
  std::atomic<bool> measuring{false}, stop{false};
  std::vector<std::thread> threads;
  for (std::size_t c = 0; c < clients; ++c)
    threads.emplace_back([&, c] {
      auto stub = v1::QueryService::NewStub(connect_channel(address, client));
      Rng rng(task_seed(o.seed, c));
      while (!stop.load(std::memory_order_relaxed)) {
        const auto t0 = Clock::now();
        const bool ok = one_call(*stub, client, rpc, n, o.k, rng);
        const auto t1 = Clock::now();
        if (!measuring.load(std::memory_order_relaxed)) continue;  // warm-up: connection, caches
        if (!ok) ++errors[c];
        latencies[c].push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto start = Clock::now();
  measuring = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  measuring = false;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  stop = true;
  for (auto& t : threads) t.join();

  Figures f{rpc, clients, 0, 0, elapsed, 0, 0, 0};
  std::vector<double> all;
  for (std::size_t c = 0; c < clients; ++c) {
    all.insert(all.end(), latencies[c].begin(), latencies[c].end());
    f.errors += errors[c];
  }
  f.calls = all.size();
  if (!all.empty()) {
    std::sort(all.begin(), all.end());
    const auto at = [&](double q) {
      return all[std::min(all.size() - 1, static_cast<std::size_t>(q * static_cast<double>(all.size())))];
    };
    f.p50_ms = at(0.50);
    f.p99_ms = at(0.99);
    f.max_ms = all.back();
  }
  return f;
}

int run_bench_serve(const BenchServeOptions& o, const GlobalOptions& global) {
  ClientOptions client;
  if (!o.token_file.empty()) client.token = read_secret_file(o.token_file, "--token-file");
  client.own_connection = true;
  std::unique_ptr<QueryServer> server;
  std::string address = o.address;
  if (address.empty()) {
    QueryServer::Options so;
    so.listen = "127.0.0.1:0";
    so.token = client.token;
    server = QueryServer::start(o.results, so);
    address = fmt::format("127.0.0.1:{}", server->port());
  }
  // The shape count, from the server itself.
  std::uint32_t n = 0;
  {
    auto stub = v1::QueryService::NewStub(connect_channel(address, client));
    grpc::ClientContext context;
    prepare_call(context, client);
    v1::StoreStatus status;
    const grpc::Status s = stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status);
    if (!s.ok()) throw IoError(fmt::format("{}: GetStoreStatus failed: {}", address, s.error_message()));
    n = status.shape_count();
    spdlog::info("bench serve: {} shapes, {} of {} pairs committed, {} cores, {:.1f} s per step", n, status.pairs_committed(),
                 status.pairs_total(), std::thread::hardware_concurrency(), o.seconds);
  }
  if (n < 2) throw InvalidInput(o.results + ": the store needs at least 2 shapes");

  std::vector<Figures> rows;
  if (!global.json)
    std::cout << fmt::format("{:<18} {:>7} {:>9} {:>10} {:>9} {:>9} {:>9} {:>7}\n", "rpc", "clients", "calls", "calls/s",
                             "p50 ms", "p99 ms", "max ms", "errors")
              << std::flush;
  for (const std::string& rpc : o.rpcs)
    for (std::size_t c : o.clients) {
      const Figures f = measure(address, client, rpc, c, n, o);
      rows.push_back(f);
      if (!global.json)
        std::cout << fmt::format("{:<18} {:>7} {:>9} {:>10.0f} {:>9.3f} {:>9.3f} {:>9.3f} {:>7}\n", f.rpc, f.clients, f.calls,
                                 f.rate(), f.p50_ms, f.p99_ms, f.max_ms, f.errors)
                  << std::flush;
    }
  if (global.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const Figures& f : rows)
      out.push_back({{"rpc", f.rpc},
                     {"clients", f.clients},
                     {"calls", f.calls},
                     {"seconds", f.seconds},
                     {"calls_per_second", f.rate()},
                     {"p50_ms", f.p50_ms},
                     {"p99_ms", f.p99_ms},
                     {"max_ms", f.max_ms},
                     {"errors", f.errors}});
    std::cout << nlohmann::json{{"shapes", n}, {"cores", std::thread::hardware_concurrency()}, {"rows", out}}.dump(2) << "\n";
  }
  if (server) server->shutdown(std::chrono::seconds(2));
  const bool any_error = std::any_of(rows.begin(), rows.end(), [](const Figures& f) { return f.errors > 0; });
  return any_error ? kExitSoftware : kExitOk;
}

}  // namespace

void add_bench_serve_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchServeOptions>();
  CLI::App* cmd = bench.add_subcommand("serve", "Latency and throughput of the gRPC query service on loopback");
  cmd->add_option("results", o->results, "Result store folder to serve")->required();
  cmd->add_option("--address", o->address, "Measure a running server instead of one started in this process");
  cmd->add_option("--token-file", o->token_file, "The server's bearer token")->check(CLI::ExistingFile);
  cmd->add_option("--clients", o->clients, "Concurrent clients of each step")->delimiter(',')->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "Measured seconds per step (after 0.3 s of warm-up)")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  cmd->add_option("-k", o->k, "Neighbours per Nearest call")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the pairs the clients ask for")->capture_default_str();
  cmd->add_option("--rpcs", o->rpcs, "RPCs to measure")
      ->delimiter(',')
      ->check(CLI::IsMember({"GetDistance", "Nearest", "GetCorrespondence"}))
      ->capture_default_str();
  cmd->footer(
      examples({"topomorph bench serve chairs.results", "topomorph --json bench serve chairs.results --clients 32 --seconds 5"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_bench_serve(*o, global); }; });
}

}  // namespace topomorph::engine
