// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a client's connection to `topomorph serve` (what `query` and `bench serve` use).
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

namespace topomorph::engine {

struct ClientOptions {
  /// PEM of the CA that signed the server's certificate; empty = plaintext.
  std::string tls_ca_pem;
  /// Bearer token sent as `authorization: Bearer <token>`; empty = none.
  std::string token;
  /// Each call's deadline.
  std::chrono::milliseconds timeout{10000};
  /// Largest message received.
  int max_message_bytes = 4 << 20;
  /// A connection of its own instead of one shared with other channels to the same address.
  bool own_connection = false;
  /// gRPC's retry filter (transparent retries of calls a server refused before seeing them). Off
  /// in the load generator: it buffers every call's messages for a possible replay, which cost
  /// about a tenth of the client's CPU per GetDistance, and no retry policy is configured anyway.
  bool retries = true;
};

/// A channel to `address` (host:port or unix:PATH), without channelz accounting (per-call counters
/// nothing here reads).
[[nodiscard]] std::shared_ptr<grpc::Channel> connect_channel(const std::string& address, const ClientOptions& options);

/// Sets a call's deadline and its authorization metadata.
void prepare_call(grpc::ClientContext& context, const ClientOptions& options);

}  // namespace topomorph::engine
