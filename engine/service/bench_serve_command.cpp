// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench serve RESULTS` — latency (p50 / p99) and throughput of the query
// service on loopback: GetDistance, Nearest-k, GetCorrespondence and LiveInBetween at 1, 8 and 32
// concurrent clients. The server is a separate `topomorph serve` process this command starts (or
// the running server at --address), so the load generator never shares the server's threads.
// Clients are virtual: each has its own connection and exactly one call in flight, issued again
// as soon as the last one completed; a few driver threads (--driver-threads) run them through
// completion queues, so 32 clients do not cost 32 client threads on the server's cores.
// Besides latency and rate, each step reports the CPU time per call of the server (the started one,
// or the one at --address named by --server-pid) and of the load generator (from /proc), which the
// machine's other load changes far less than it changes latency.
// Closed loop by default (latency = clients / throughput, Little's law); --rate R paces the clients
// to R calls/s in all and counts each call's latency from the time it was due, which is how a
// latency goal "at R calls/s" is judged. The load generator's channels have no retry filter.
// Pairs come from a seeded generator; LiveInBetween explores a small working set of pairs
// (--live-pairs, prepared by the warm-up) at random t, as an interactive explorer does.
#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <queue>
#include <regex>
#include <thread>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "engine/cli/exit_codes.h"
#include "engine/service/client_channel.h"
#include "engine/service/secret_file.h"
#include "engine/service/service_commands.h"
#include "topomorph/v1/query_service.grpc.pb.h"

namespace topomorph::engine {
namespace {

using Clock = std::chrono::steady_clock;

/// CPU seconds (user + system) process `pid` used so far, from /proc/PID/stat; -1 when unreadable.
double process_cpu_seconds(pid_t pid) {
  std::FILE* f = std::fopen(fmt::format("/proc/{}/stat", pid).c_str(), "r");
  if (f == nullptr) return -1;
  char text[1024] = {};
  const std::size_t got = std::fread(text, 1, sizeof text - 1, f);
  std::fclose(f);
  // Fields after the command name (which may hold spaces) begin after its closing parenthesis.
  const char* p = std::strrchr(text, ')');
  if (got == 0 || p == nullptr) return -1;
  unsigned long long utime = 0, stime = 0;
  if (std::sscanf(p + 1, " %*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %llu %llu", &utime, &stime) != 2) return -1;
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

struct BenchServeOptions {
  std::string results;
  std::string address;  ///< empty = start `topomorph serve RESULTS` on 127.0.0.1:0
  int server_pid = 0;   ///< with --address: the server's process id, whose CPU time is measured (0 = none)
  std::string token_file;
  std::vector<std::string> server_flags;  ///< extra flags of the started server
  std::vector<std::size_t> clients{1, 8, 32};
  double seconds = 2.0;
  std::uint32_t k = 5;
  std::uint64_t seed = 2026;
  std::size_t driver_threads = 2;
  double rate = 0;              ///< calls/s offered by all clients together; 0 = closed loop (each client as fast as it can)
  bool client_retries = false;  ///< gRPC's retry filter in the load generator's channels
  std::size_t live_pairs = 4;
  std::vector<std::string> rpcs{"GetDistance", "Nearest", "GetCorrespondence", "LiveInBetween"};
};

struct Figures {
  std::string rpc;
  std::size_t clients = 0;
  std::uint64_t calls = 0;
  std::uint64_t errors = 0;
  double seconds = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
  std::string first_error;
  double server_cpu_us = -1;  ///< server CPU (user + system) per call, µs; -1 when not measured
  double client_cpu_us = 0;   ///< this load generator's CPU per call, µs
  [[nodiscard]] double rate() const { return seconds > 0 ? static_cast<double>(calls) / seconds : 0.0; }
};

/// A `topomorph serve` child process on an ephemeral loopback port, stopped with SIGTERM.
class ServerProcess {
 public:
  ServerProcess(const std::string& results, const std::string& token_file, const std::vector<std::string>& flags) {
    int out[2];
    if (::pipe(out) != 0) throw IoError("bench serve: cannot make a pipe to the server");
    std::vector<std::string> args{"/proc/self/exe", "serve", results, "--listen", "127.0.0.1:0"};
    if (!token_file.empty()) args.insert(args.end(), {"--token-file", token_file});
    args.insert(args.end(), flags.begin(), flags.end());
    const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
    pid_ = ::fork();
    if (pid_ < 0) throw IoError("bench serve: cannot start the server (fork failed)");
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    std::string text;
    const std::regex line("listening 127\\.0\\.0\\.1:0 port ([0-9]+)");
    char buffer[512];
    std::smatch m;
    while (!std::regex_search(text, m, line)) {
      const ssize_t got = ::read(out[0], buffer, sizeof buffer);
      if (got <= 0) break;
      text.append(buffer, static_cast<std::size_t>(got));
    }
    ::close(out[0]);
    if (!std::regex_search(text, m, line)) {
      stop();
      throw IoError("bench serve: the server did not start (see its log above)");
    }
    address_ = "127.0.0.1:" + m[1].str();
  }
  ~ServerProcess() { stop(); }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  [[nodiscard]] const std::string& address() const { return address_; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  std::string address_;
};

/// What the calls are about: the shape count and the working set of LiveInBetween.
struct Workload {
  std::uint32_t n = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> live_pairs;
};

/// One call in flight.
struct Pending {
  std::size_t client = 0;
  Clock::time_point start;
  grpc::ClientContext context;
  grpc::Status status;
  virtual ~Pending() = default;
};
template <class Response>
struct PendingOf final : Pending {
  Response response;
  std::unique_ptr<grpc::ClientAsyncResponseReader<Response>> reader;
};

template <class Response, class Request, class Prepare>
void launch(std::unique_ptr<PendingOf<Response>> p, const Request& request, Prepare prepare, grpc::CompletionQueue* cq) {
  p->reader = prepare(&p->context, request, cq);
  p->reader->StartCall();
  PendingOf<Response>* raw = p.release();
  raw->reader->Finish(&raw->response, &raw->status, static_cast<Pending*>(raw));
}

/// Starts one call of `rpc` for `client` on `cq`, its arguments drawn from `rng`.
/// Its latency counts from `due` (the time the call was meant to be sent), or from now when
/// `due` is unset (closed loop).
void start_call(v1::QueryService::Stub& stub, const ClientOptions& options, const std::string& rpc, const Workload& w,
                std::uint32_t k, Rng& rng, std::size_t client, grpc::CompletionQueue* cq,
                std::optional<Clock::time_point> due = std::nullopt) {
  const auto a = static_cast<std::uint32_t>(rng.next() % w.n);
  auto b = static_cast<std::uint32_t>(rng.next() % (w.n - 1));
  if (b >= a) ++b;
  const auto init = [&](Pending& p) {
    p.client = client;
    prepare_call(p.context, options);
    p.start = due ? *due : Clock::now();
  };
  if (rpc == "GetDistance") {
    auto p = std::make_unique<PendingOf<v1::Distance>>();
    init(*p);
    v1::GetDistanceRequest request;
    request.mutable_a()->set_id(a);
    request.mutable_b()->set_id(b);
    launch(
        std::move(p), request, [&](auto* c, const auto& r, auto* q) { return stub.PrepareAsyncGetDistance(c, r, q); }, cq);
  } else if (rpc == "Nearest") {
    auto p = std::make_unique<PendingOf<v1::NearestShapes>>();
    init(*p);
    v1::NearestRequest request;
    request.mutable_shape()->set_id(a);
    request.set_k(k);
    launch(
        std::move(p), request, [&](auto* c, const auto& r, auto* q) { return stub.PrepareAsyncNearest(c, r, q); }, cq);
  } else if (rpc == "GetCorrespondence") {
    auto p = std::make_unique<PendingOf<v1::Correspondence>>();
    init(*p);
    v1::GetCorrespondenceRequest request;
    request.mutable_a()->set_id(a);
    request.mutable_b()->set_id(b);
    launch(
        std::move(p), request, [&](auto* c, const auto& r, auto* q) { return stub.PrepareAsyncGetCorrespondence(c, r, q); }, cq);
  } else {
    auto p = std::make_unique<PendingOf<v1::InBetween>>();
    init(*p);
    const auto& [s, t] = w.live_pairs[rng.next() % w.live_pairs.size()];
    v1::LiveInBetweenRequest request;
    request.mutable_a()->set_id(s);
    request.mutable_b()->set_id(t);
    request.set_t(rng.uniform());
    launch(
        std::move(p), request, [&](auto* c, const auto& r, auto* q) { return stub.PrepareAsyncLiveInBetween(c, r, q); }, cq);
  }
}

Figures measure(const std::string& address, const ClientOptions& options, const std::string& rpc, std::size_t clients,
                const Workload& w, const BenchServeOptions& o, pid_t server_pid) {
  const std::size_t drivers = std::max<std::size_t>(1, std::min(o.driver_threads, clients));
  std::vector<std::unique_ptr<v1::QueryService::Stub>> stubs;
  for (std::size_t c = 0; c < clients; ++c) stubs.push_back(v1::QueryService::NewStub(connect_channel(address, options)));
  std::vector<std::vector<double>> latencies(drivers);
  std::vector<std::uint64_t> errors(drivers, 0);
  std::vector<std::string> first_error(drivers);
  std::atomic<bool> measuring{false}, stop{false};
  // Paced (--rate R): client c sends its calls at base + (j + c / clients) * clients / R, j = 0, 1, …
  // (R in all, evenly staggered); a call whose predecessor is still in flight goes out as soon as
  // that one completes, and its latency still counts from its due time, so a slow server cannot
  // lower the offered rate unseen (no coordinated omission).
  const bool paced = o.rate > 0;
  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(paced ? static_cast<double>(clients) / o.rate : 0.0));
  const Clock::time_point base = Clock::now() + std::chrono::milliseconds(20);
  std::vector<std::thread> threads;
  for (std::size_t d = 0; d < drivers; ++d)
    threads.emplace_back([&, d] {
      grpc::CompletionQueue cq;
      std::vector<Rng> rngs;
      std::vector<Clock::time_point> due;  // per local client: the due time of its next call
      using Slot = std::pair<Clock::time_point, std::size_t>;
      std::priority_queue<Slot, std::vector<Slot>, std::greater<>> idle;  // paced clients waiting for their due time
      std::size_t in_flight = 0;
      for (std::size_t c = d; c < clients; c += drivers) {
        rngs.emplace_back(task_seed(o.seed, c));
        if (paced) {
          due.push_back(base + std::chrono::duration_cast<Clock::duration>(
                                   interval * (static_cast<double>(c) / static_cast<double>(clients))));
          idle.emplace(due.back(), c);
        } else {
          start_call(*stubs[c], options, rpc, w, o.k, rngs.back(), c, &cq);
          ++in_flight;
        }
      }
      void* tag = nullptr;
      bool ok = false;
      while (true) {
        const bool stopping = stop.load(std::memory_order_relaxed);
        while (!stopping && !idle.empty() && idle.top().first <= Clock::now()) {
          const auto [when, c] = idle.top();
          idle.pop();
          start_call(*stubs[c], options, rpc, w, o.k, rngs[c / drivers], c, &cq, when);
          ++in_flight;
        }
        if (in_flight == 0 && (stopping || idle.empty())) break;
        // Wake for the next completion, the next due call, or (at most every 10 ms) to see `stop`.
        Clock::time_point wake = Clock::now() + std::chrono::milliseconds(10);
        if (!stopping && !idle.empty()) wake = std::min(wake, idle.top().first);
        const auto status = cq.AsyncNext(&tag, &ok, std::chrono::system_clock::now() + (wake - Clock::now()));
        if (status == grpc::CompletionQueue::SHUTDOWN) break;
        if (status == grpc::CompletionQueue::TIMEOUT) continue;
        std::unique_ptr<Pending> p(static_cast<Pending*>(tag));
        const auto t1 = Clock::now();
        --in_flight;
        if (measuring.load(std::memory_order_relaxed)) {  // else warm-up: connections, caches
          latencies[d].push_back(std::chrono::duration<double, std::milli>(t1 - p->start).count());
          if (!ok || !p->status.ok()) {
            if (errors[d]++ == 0) first_error[d] = p->status.error_message();
          }
        }
        if (stop.load(std::memory_order_relaxed)) continue;
        const std::size_t c = p->client;
        if (!paced) {
          start_call(*stubs[c], options, rpc, w, o.k, rngs[c / drivers], c, &cq);
          ++in_flight;
          continue;
        }
        Clock::time_point& next = due[c / drivers];
        next += interval;
        if (next <= t1) {
          start_call(*stubs[c], options, rpc, w, o.k, rngs[c / drivers], c, &cq, next);
          ++in_flight;
        } else {
          idle.emplace(next, c);
        }
      }
      cq.Shutdown();
      while (cq.Next(&tag, &ok)) delete static_cast<Pending*>(tag);
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double server_cpu0 = server_pid > 0 ? process_cpu_seconds(server_pid) : -1;
  const double client_cpu0 = process_cpu_seconds(::getpid());
  const auto start = Clock::now();
  measuring = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  measuring = false;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double server_cpu = server_pid > 0 ? process_cpu_seconds(server_pid) - server_cpu0 : -1;
  const double client_cpu = process_cpu_seconds(::getpid()) - client_cpu0;
  stop = true;
  for (auto& t : threads) t.join();

  Figures f{rpc, clients, 0, 0, elapsed, 0, 0, 0, {}};
  std::vector<double> all;
  for (std::size_t d = 0; d < drivers; ++d) {
    all.insert(all.end(), latencies[d].begin(), latencies[d].end());
    f.errors += errors[d];
    if (f.first_error.empty()) f.first_error = first_error[d];
  }
  f.calls = all.size();
  if (f.calls > 0) {
    if (server_cpu0 >= 0 && server_cpu >= 0) f.server_cpu_us = 1e6 * server_cpu / static_cast<double>(f.calls);
    f.client_cpu_us = 1e6 * client_cpu / static_cast<double>(f.calls);
  }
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

/// The working set of LiveInBetween: `count` seeded pairs whose live in-between the server answers
/// (each asked once here, which also prepares it).
std::vector<std::pair<std::uint32_t, std::uint32_t>> live_working_set(v1::QueryService::Stub& stub, const ClientOptions& options,
                                                                      std::uint32_t n, std::size_t count, std::uint64_t seed) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  Rng rng(task_seed(seed, 0xb1e9d));
  std::string last_error;
  for (std::size_t tries = 0; pairs.size() < count && tries < 20 * count; ++tries) {
    const auto a = static_cast<std::uint32_t>(rng.next() % n);
    auto b = static_cast<std::uint32_t>(rng.next() % (n - 1));
    if (b >= a) ++b;
    if (std::find(pairs.begin(), pairs.end(), std::pair{a, b}) != pairs.end()) continue;
    grpc::ClientContext context;
    ClientOptions slow = options;
    slow.timeout = std::chrono::seconds(120);
    prepare_call(context, slow);
    v1::LiveInBetweenRequest request;
    request.mutable_a()->set_id(a);
    request.mutable_b()->set_id(b);
    request.set_t(0.5);
    v1::InBetween response;
    const grpc::Status s = stub.LiveInBetween(&context, request, &response);
    if (s.ok())
      pairs.emplace_back(a, b);
    else
      last_error = s.error_message();
  }
  if (pairs.empty()) throw InvalidInput("bench serve: no pair of the store has a live in-between (" + last_error + ")");
  return pairs;
}

int run_bench_serve(const BenchServeOptions& o, const GlobalOptions& global) {
  ClientOptions client;
  if (!o.token_file.empty()) client.token = read_secret_file(o.token_file, "--token-file");
  client.own_connection = true;
  client.retries = o.client_retries;
  std::unique_ptr<ServerProcess> server;
  std::string address = o.address;
  if (address.empty()) {
    server = std::make_unique<ServerProcess>(o.results, o.token_file, o.server_flags);
    address = server->address();
  }
  Workload w;
  auto stub = v1::QueryService::NewStub(connect_channel(address, client));
  {
    grpc::ClientContext context;
    prepare_call(context, client);
    v1::StoreStatus status;
    const grpc::Status s = stub->GetStoreStatus(&context, v1::GetStoreStatusRequest{}, &status);
    if (!s.ok()) throw IoError(fmt::format("{}: GetStoreStatus failed: {}", address, s.error_message()));
    w.n = status.shape_count();
    spdlog::info("bench serve: {} shapes, {} of {} pairs committed, {} cores, server {}, {:.1f} s per step", w.n,
                 status.pairs_committed(), status.pairs_total(), std::thread::hardware_concurrency(),
                 server ? "started as a separate process" : address, o.seconds);
    spdlog::info("bench serve: {} driver thread(s); {}", o.driver_threads,
                 o.rate > 0 ? fmt::format("paced at {:.0f} calls/s offered in all", o.rate)
                            : std::string("closed loop (each client sends again when its call completes)"));
  }
  if (w.n < 2) throw InvalidInput(o.results + ": the store needs at least 2 shapes");
  if (std::find(o.rpcs.begin(), o.rpcs.end(), "LiveInBetween") != o.rpcs.end())
    w.live_pairs = live_working_set(*stub, client, w.n, o.live_pairs, o.seed);

  std::vector<Figures> rows;
  if (!global.json)
    std::cout << fmt::format("{:<18} {:>7} {:>9} {:>10} {:>9} {:>9} {:>9} {:>7} {:>12} {:>12}\n", "rpc", "clients", "calls",
                             "calls/s", "p50 ms", "p99 ms", "max ms", "errors", "server µs/call", "client µs/call")
              << std::flush;
  for (const std::string& rpc : o.rpcs)
    for (std::size_t c : o.clients) {
      const Figures f = measure(address, client, rpc, c, w, o, server ? server->pid() : (o.server_pid > 0 ? o.server_pid : -1));
      rows.push_back(f);
      if (f.errors > 0) spdlog::warn("{} at {} clients: {} errors, the first: {}", f.rpc, f.clients, f.errors, f.first_error);
      if (!global.json)
        std::cout << fmt::format("{:<18} {:>7} {:>9} {:>10.0f} {:>9.3f} {:>9.3f} {:>9.3f} {:>7} {:>12.1f} {:>12.1f}\n", f.rpc,
                                 f.clients, f.calls, f.rate(), f.p50_ms, f.p99_ms, f.max_ms, f.errors, f.server_cpu_us,
                                 f.client_cpu_us)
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
                     {"errors", f.errors},
                     {"server_cpu_us_per_call", f.server_cpu_us < 0 ? nlohmann::json(nullptr) : nlohmann::json(f.server_cpu_us)},
                     {"client_cpu_us_per_call", f.client_cpu_us}});
    std::cout << nlohmann::json{{"shapes", w.n},
                                {"offered_calls_per_second", o.rate > 0 ? nlohmann::json(o.rate) : nlohmann::json(nullptr)},
                                {"driver_threads", o.driver_threads},
                                {"cores", std::thread::hardware_concurrency()},
                                {"server", server ? "process" : "address"},
                                {"live_pairs", w.live_pairs.size()},
                                {"rows", out}}
                     .dump(2)
              << "\n";
  }
  // Close this client's connection first: a server's shutdown waits (up to its grace) for every
  // connection to go, and nothing here would poll this idle one to see the server's GOAWAY.
  stub.reset();
  if (server) server->stop();
  const bool any_error = std::any_of(rows.begin(), rows.end(), [](const Figures& f) { return f.errors > 0; });
  return any_error ? kExitSoftware : kExitOk;
}

}  // namespace

void add_bench_serve_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchServeOptions>();
  CLI::App* cmd = bench.add_subcommand("serve", "Latency and throughput of the gRPC query service on loopback");
  cmd->add_option("results", o->results, "Result store folder to serve")->required();
  CLI::Option* address =
      cmd->add_option("--address", o->address, "Measure this running server instead of starting `topomorph serve RESULTS`");
  cmd->add_option("--server-pid", o->server_pid,
                  "With --address: the process id of that server, so its CPU time per call is measured too")
      ->check(CLI::PositiveNumber)
      ->needs(address);
  cmd->add_option("--token-file", o->token_file, "The server's bearer token")->check(CLI::ExistingFile);
  cmd->add_option("--server-flag", o->server_flags,
                  "A flag for the started server (repeatable), e.g. --server-flag=--refresh-ms=500")
      ->allow_extra_args(false);
  cmd->add_option("--clients", o->clients, "Concurrent clients of each step")->delimiter(',')->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "Measured seconds per step (after 0.3 s of warm-up)")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  cmd->add_option("-k", o->k, "Neighbours per Nearest call")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the pairs the clients ask for")->capture_default_str();
  cmd->add_option("--rate", o->rate,
                  "Offer this many calls/s in all (paced; latency counted from each call's due time) instead of "
                  "a closed loop")
      ->check(CLI::Range(1.0, 1e7));
  cmd->add_option("--driver-threads", o->driver_threads, "Load-generator threads driving the clients")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--with-retries", o->client_retries, "Keep gRPC's retry filter in the load generator's channels");
  cmd->add_option("--live-pairs", o->live_pairs, "Pairs LiveInBetween explores (prepared by the warm-up)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--rpcs", o->rpcs, "RPCs to measure")
      ->delimiter(',')
      ->check(CLI::IsMember({"GetDistance", "Nearest", "GetCorrespondence", "LiveInBetween"}))
      ->capture_default_str();
  cmd->footer(examples({"topomorph bench serve chairs.results",
                        "topomorph --json bench serve chairs.results --clients 32 --seconds 5 --rpcs GetDistance",
                        "topomorph bench serve chairs.results --address 127.0.0.1:50051"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_bench_serve(*o, global); }; });
}

}  // namespace topomorph::engine
