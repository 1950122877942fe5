// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the gRPC server of `topomorph serve` — one QueryService over one result store, the
// standard health service and server reflection (v1alpha in gRPC 1.51), plaintext or TLS, and a
// refresher that takes in the batches a running writer commits.
//
// Threads and per-call cost (gRPC 1.51, Debian 12; measured on the 2-core host, issue 13):
//  - The hot RPCs (callback API, query_service.h) run on gRPC's callback completion queue, which
//    1.51 serves with max(2, cores / 2) "nexting" threads that also poll the sockets: one thread
//    reads a request, runs the handler and writes the answer, with no hand-off to a pool. Under a
//    GetDistance load these two threads were 98 % of the server's CPU; on 2 cores that is one
//    thread per core, so nothing here adds threads to them (their count is gRPC's, not settable).
//  - The synchronous RPCs run on gRPC's sync-server pool: 1 completion queue, 1-2 idle pollers,
//    one thread per call in flight. LiveInBetween, the one that computes for milliseconds, can be
//    limited to N computing at once, oldest first (`serve --live-slots N`, fifo_gate.h); off by
//    default: on the shared 2-core host it cut the tail in one measurement (p99 122 -> 33-45 ms)
//    and not in another (p99 ~100 ms either way, p50 15-17 -> 20-26 ms, a smaller CPU share).
//  - Where the CPU goes (perf, GetDistance at 32 clients): gRPC core ~50 %, kernel (loopback TCP,
//    epoll, futex wake-ups) ~26 %, libc/gpr/absl/protobuf ~12 %; the handler itself (id checks,
//    one read of the in-memory distance matrix under a shared lock) under 1 %. What this server
//    turns off: Abseil's mutex deadlock detection (Debian's Abseil is a debug build; ~5 % of the
//    samples were its lock-graph bookkeeping, grpc_runtime.h) and channelz (per-call counters for
//    an admin service not registered here).
//  - Kept on, on purpose: deadlines (each call with one arms a server timer), the message-size
//    limit (so no GRPC_ARG_MINIMAL_STACK), HTTP/2 BDP probing (mesh streams to distant clients
//    need the window it grows), health and reflection (no per-call cost to other RPCs).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

namespace topomorph::engine {

class QueryServer {
 public:
  struct Options {
    /// host:port (port 0 = an ephemeral port, see port()), or unix:PATH.
    std::string listen = "127.0.0.1:50051";
    /// PEM texts of the server certificate chain and its private key; both empty = plaintext.
    std::string tls_cert_pem;
    std::string tls_key_pem;
    /// Bearer token QueryService calls must present; empty = none. Health and reflection are open
    /// (probes and discovery carry no store data).
    std::string token;
    /// Largest message received or sent, bytes (gRPC's default is 4 MiB).
    int max_message_bytes = 4 << 20;
    /// How often the store's journal is looked at for newly committed batches.
    std::chrono::milliseconds refresh_interval{100};
    /// Bytes of decoded correspondences kept in memory.
    std::size_t correspondence_cache_bytes = std::size_t{256} << 20;
    /// LiveInBetween calls computing at once, the rest waiting oldest first; 0 = no limit.
    std::size_t live_slots = 0;
  };

  /// Opens the store, binds and starts serving.
  /// \throw MissingInput / StoreError from opening the store; InvalidInput when the options are
  /// inconsistent (a non-loopback address without a token, a certificate without its key);
  /// IoError when the address cannot be bound
  [[nodiscard]] static std::unique_ptr<QueryServer> start(const std::filesystem::path& results, const Options& options);
  ~QueryServer();
  QueryServer(const QueryServer&) = delete;
  QueryServer& operator=(const QueryServer&) = delete;

  /// The TCP port bound (the chosen one when Options::listen asked for port 0; 0 for unix:).
  [[nodiscard]] int port() const;
  /// Stops accepting calls, marks health NOT_SERVING, lets in-flight calls finish for up to
  /// `grace`, then cancels what is left and stops the refresher. Idempotent.
  void shutdown(std::chrono::milliseconds grace);

 private:
  struct Impl;
  explicit QueryServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// True when `listen` (host:port, [v6]:port or unix:PATH) can only be reached from this machine:
/// localhost, 127.0.0.0/8, ::1, or a unix socket.
[[nodiscard]] bool is_loopback_address(const std::string& listen);

}  // namespace topomorph::engine
