// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph serve RESULTS` — the gRPC query service over a result store, until SIGTERM
// or SIGINT (then in-flight calls finish, for up to --grace-seconds).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "engine/cli/exit_codes.h"
#include "engine/service/query_server.h"
#include "engine/service/secret_file.h"
#include "engine/service/service_commands.h"
#include "storage/file_util.h"

namespace topomorph::engine {
namespace {

struct ServeOptions {
  std::string results;
  std::string listen = "127.0.0.1:50051";
  std::string tls_cert;
  std::string tls_key;
  std::string token_file;
  int max_message_bytes = 4 << 20;
  int refresh_ms = 100;
  double grace_seconds = 10.0;
  std::size_t live_slots = 0;
};

int run_serve(const ServeOptions& o, const GlobalOptions& global) {
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    spdlog::error("usage: TLS needs both --tls-cert and --tls-key");
    return kExitUsage;
  }
  QueryServer::Options options;
  options.listen = o.listen;
  options.max_message_bytes = o.max_message_bytes;
  options.refresh_interval = std::chrono::milliseconds(o.refresh_ms);
  options.live_slots = o.live_slots;
  if (!o.token_file.empty()) options.token = read_secret_file(o.token_file, "--token-file");
  if (!is_loopback_address(o.listen) && options.token.empty()) {
    spdlog::error(
        "usage: refusing to listen on {} without --token-file: a non-loopback address lets anyone who reaches the port "
        "read the store (use 127.0.0.1:PORT, or give a token file, preferably with --tls-cert/--tls-key)",
        o.listen);
    return kExitUsage;
  }
  if (!is_loopback_address(o.listen) && o.tls_cert.empty())
    spdlog::warn("listening on {} without TLS: the bearer token travels in plain text", o.listen);
  if (!o.tls_cert.empty()) {
    options.tls_cert_pem = storage::read_file(o.tls_cert);
    options.tls_key_pem = read_secret_file(o.tls_key, "--tls-key");
  }

  // SIGTERM and SIGINT are taken synchronously by this thread (sigwait): blocked before the
  // server's threads start, so they inherit the mask and no handler runs inside gRPC.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const auto server = QueryServer::start(o.results, options);
  if (global.json)
    std::cout << nlohmann::json{{"event", "listening"},
                                {"listen", o.listen},
                                {"port", server->port()},
                                {"tls", !o.tls_cert.empty()},
                                {"auth", !options.token.empty()}}
                     .dump()
              << std::endl;
  else
    std::cout << fmt::format("listening {} port {}{}{}", o.listen, server->port(), o.tls_cert.empty() ? "" : " tls",
                             options.token.empty() ? "" : " token")
              << std::endl;
  spdlog::info("serving {} on {} (port {}); SIGTERM or SIGINT stops", o.results, o.listen, server->port());
  int signal = 0;
  sigwait(&signals, &signal);
  spdlog::info("signal {}: finishing in-flight calls (at most {} s)", signal, o.grace_seconds);
  server->shutdown(std::chrono::milliseconds(static_cast<long>(o.grace_seconds * 1000)));
  spdlog::info("stopped");
  return kExitOk;
}

}  // namespace

void add_serve_command(CLI::App& app, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* cmd = app.add_subcommand("serve", "Serve a result store over gRPC (topomorph.v1.QueryService, health, reflection)");
  cmd->add_option("results", o->results, "Result store folder (allpairs --out); may still be written")->required();
  cmd->add_option("--listen", o->listen, "host:port to bind (port 0 = any free port, printed on stdout) or unix:PATH")
      ->capture_default_str();
  cmd->add_option("--tls-cert", o->tls_cert, "PEM certificate chain: serve TLS");
  cmd->add_option("--tls-key", o->tls_key, "PEM private key of --tls-cert");
  cmd->add_option("--token-file", o->token_file,
                  "File holding the bearer token every query must present (required off loopback)");
  cmd->add_option("--max-message-bytes", o->max_message_bytes, "Largest message received or sent")
      ->check(CLI::Range(1024, 1 << 30))
      ->capture_default_str();
  cmd->add_option("--refresh-ms", o->refresh_ms, "How often to look for batches a running writer committed")
      ->check(CLI::Range(1, 60000))
      ->capture_default_str();
  cmd->add_option("--grace-seconds", o->grace_seconds, "On SIGTERM/SIGINT, how long in-flight calls may finish")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--live-slots", o->live_slots,
                  "LiveInBetween calls computing at once (the rest wait, oldest first); 0 = no limit")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  cmd->footer(examples({"topomorph serve chairs.results",
                        "topomorph serve chairs.results --listen 0.0.0.0:50051 --token-file token "
                        "--tls-cert server.crt --tls-key server.key"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_serve(*o, global); }; });
}

}  // namespace topomorph::engine
