// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the gRPC server of `topomorph serve`.
#include "engine/service/query_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/common/errors.h"
#include "engine/service/grpc_runtime.h"
#include "engine/service/query_service.h"
#include "storage/analysis_store.h"
#include "storage/result_schema.h"
#include "storage/store_reader.h"
#include "topomorph/v1/query_service.pb.h"

namespace topomorph::engine {

namespace {
constexpr const char* kServiceName = "topomorph.v1.QueryService";

/// The service's descriptor, for reflection. query_service.pb.cc defines no message, so nothing
/// would pull it out of the static proto library and its descriptor would never be registered
/// (reflection then answers "Symbol not found"): its descriptor table is referenced here through a
/// volatile store the optimiser cannot drop, and the lookup checks the registration.
void require_service_descriptor() {
  static const void* volatile table = &descriptor_table_topomorph_2fv1_2fquery_5fservice_2eproto;
  (void)table;
  if (google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(kServiceName) == nullptr)
    throw std::logic_error(std::string(kServiceName) + ": descriptor not linked; reflection could not describe it");
}
/// Server channel arguments: channelz off (its per-call counters and time stamps serve an admin
/// service this server does not register). HTTP/2 BDP probing stays on: mesh streams to distant
/// clients need the flow-control window it grows.
void apply_server_tuning(grpc::ServerBuilder& builder) { builder.AddChannelArgument(GRPC_ARG_ENABLE_CHANNELZ, 0); }
}  // namespace

bool is_loopback_address(const std::string& listen) {
  if (listen.rfind("unix:", 0) == 0) return true;
  std::string host;
  if (!listen.empty() && listen.front() == '[') {
    const auto close = listen.find(']');
    if (close == std::string::npos) return false;
    host = listen.substr(1, close - 1);
  } else {
    const auto colon = listen.rfind(':');
    host = colon == std::string::npos ? listen : listen.substr(0, colon);
  }
  if (host == "localhost" || host == "::1" || host == "ip6-localhost") return true;
  // 127.0.0.0/8 in dotted form.
  if (host.rfind("127.", 0) != 0) return false;
  int dots = 0;
  for (char c : host) {
    if (c == '.')
      ++dots;
    else if (c < '0' || c > '9')
      return false;
  }
  return dots == 3;
}

struct QueryServer::Impl {
  std::filesystem::path results;
  std::shared_ptr<storage::StoreReader> reader;
  std::unique_ptr<QueryService> service;
  std::unique_ptr<grpc::Server> server;
  int port = 0;
  std::chrono::milliseconds refresh_interval{100};

  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  bool stopped = false;
  std::thread refresher;
  std::string analysis_stamp = "unread";  ///< size and mtime of analysis.h5 when last loaded
  std::string failed_analysis_stamp;      ///< the version last found unreadable (warned about once)

  /// (Re)opens RESULTS/analysis/analysis.h5 when it changed since the last look (a rerun of
  /// `topomorph analyze` publishes a new one by rename) and hands it to the service.
  void load_analysis() {
    namespace fs = std::filesystem;
    const fs::path file = results / storage::schema::kAnalysisDir / storage::schema::kAnalysisFile;
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    const std::string stamp =
        ec ? std::string("absent")
           : std::to_string(size) + "@" + std::to_string(fs::last_write_time(file, ec).time_since_epoch().count());
    if (stamp == analysis_stamp) return;
    analysis_stamp = stamp;
    if (stamp == "absent") {
      service->set_analysis(nullptr, "collection analyses: this store has none (run `topomorph analyze RESULTS`)");
      return;
    }
    try {
      std::shared_ptr<const storage::AnalysisReader> a = storage::AnalysisReader::open(results);
      if (a->manifest().collection_fingerprint != reader->manifest().fingerprint()) {
        service->set_analysis(nullptr,
                              "collection analyses: computed from another collection (rerun `topomorph analyze RESULTS`)");
        return;
      }
      spdlog::info("analysis: serving {} section(s)", a->manifest().analyses.size());
      service->set_analysis(std::move(a), {});
    } catch (const std::exception& e) {
      // Looked at again on every refresh: the file may have been seen between its rename and the
      // journal's publish line. Logged once per file version.
      if (stamp != failed_analysis_stamp) spdlog::warn("analysis not served: {}", e.what());
      failed_analysis_stamp = stamp;
      analysis_stamp = "retry";
      service->set_analysis(nullptr, "collection analyses: unreadable or damaged (rerun `topomorph analyze RESULTS`)");
    }
  }

  void refresh_loop() {
    std::unique_lock lock(mutex);
    while (!stopping) {
      wake.wait_for(lock, refresh_interval, [this] { return stopping; });
      if (stopping) break;
      lock.unlock();
      try {
        if (reader->refresh()) spdlog::info("store: {} of {} pairs committed", reader->pairs_committed(), reader->pair_total());
      } catch (const std::exception& e) {
        // A damaged new batch: the served state stays as it was; the next look tries again.
        spdlog::warn("store refresh failed (still serving the previous state): {}", e.what());
      }
      load_analysis();
      service->rescan_blends();
      lock.lock();
    }
  }
};

QueryServer::QueryServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

QueryServer::~QueryServer() { shutdown(std::chrono::milliseconds(0)); }

std::unique_ptr<QueryServer> QueryServer::start(const std::filesystem::path& results, const Options& options) {
  if (!is_loopback_address(options.listen) && options.token.empty())
    throw InvalidInput("--listen " + options.listen +
                       ": a non-loopback address needs --token-file (anyone who can reach the port could read the store)");
  if (options.tls_cert_pem.empty() != options.tls_key_pem.empty()) throw InvalidInput("TLS needs both --tls-cert and --tls-key");
  if (options.max_message_bytes < 1024) throw InvalidInput("--max-message-bytes: at least 1024");

  auto impl = std::make_unique<Impl>();
  impl->results = results;
  impl->reader = std::shared_ptr<storage::StoreReader>(storage::StoreReader::open(results));
  impl->refresh_interval = options.refresh_interval;
  impl->service = std::make_unique<QueryService>(
      impl->reader, QueryService::Options{.token = options.token,
                                          .correspondence_cache_bytes = options.correspondence_cache_bytes,
                                          .server_version = TOPOMORPH_VERSION,
                                          .results = results,
                                          .mesh_chunk_bytes = std::min<std::size_t>(
                                              std::size_t{1} << 20, static_cast<std::size_t>(options.max_message_bytes) / 2),
                                          .live_slots = options.live_slots});

  tune_grpc_runtime();
  require_service_descriptor();
  impl->load_analysis();
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (options.tls_cert_pem.empty()) {
    credentials = grpc::InsecureServerCredentials();
  } else {
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({options.tls_key_pem, options.tls_cert_pem});
    credentials = grpc::SslServerCredentials(ssl);
  }
  builder.AddListeningPort(options.listen, credentials, &impl->port);
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  apply_server_tuning(builder);
  builder.RegisterService(impl->service.get());
  impl->server = builder.BuildAndStart();
  if (!impl->server) throw IoError("--listen " + options.listen + ": cannot bind (address in use or not local?)");
  if (options.listen.rfind("unix:", 0) != 0 && impl->port == 0)
    throw IoError("--listen " + options.listen + ": cannot bind (address in use or not local?)");
  grpc::HealthCheckServiceInterface* health = impl->server->GetHealthCheckService();
  health->SetServingStatus(kServiceName, true);
  health->SetServingStatus(true);
  impl->refresher = std::thread([p = impl.get()] { p->refresh_loop(); });
  return std::unique_ptr<QueryServer>(new QueryServer(std::move(impl)));
}

int QueryServer::port() const { return impl_->port; }

void QueryServer::shutdown(std::chrono::milliseconds grace) {
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->stopped) return;
    impl_->stopped = true;
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  if (impl_->server) {
    grpc::HealthCheckServiceInterface* health = impl_->server->GetHealthCheckService();
    health->SetServingStatus(kServiceName, false);
    health->SetServingStatus(false);
    impl_->server->Shutdown(std::chrono::system_clock::now() + grace);
    impl_->server->Wait();
  }
  if (impl_->refresher.joinable()) impl_->refresher.join();
}

}  // namespace topomorph::engine
