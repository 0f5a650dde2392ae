#include "server/service/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <openssl/pem.h>
#include <openssl/x509.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "server/common/logging.h"
#include "server/common/status_macros.h"
#include "server/http/http_gateway.h"
#include "server/localization/options.h"
#include "server/service/services.h"

namespace hyselam::service {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read the ", what, " ", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct BioDeleter {
  void operator()(BIO* bio) const { BIO_free(bio); }
};
struct X509Deleter {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyDeleter {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};

std::unique_ptr<BIO, BioDeleter> Bio(const std::string& pem) {
  return std::unique_ptr<BIO, BioDeleter>(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
}

// A certificate that parses and is valid now, and a key that parses and
// belongs to it: checked here so that a bad file is a clear error naming
// it rather than a server that cannot complete a handshake.
absl::Status CheckCertificateAndKey(const std::string& cert_path, const std::string& cert_pem,
                                    const std::string& key_path, const std::string& key_pem) {
  std::unique_ptr<X509, X509Deleter> cert(
      PEM_read_bio_X509(Bio(cert_pem).get(), nullptr, nullptr, nullptr));
  if (cert == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("the TLS certificate ", cert_path, " is not a PEM certificate"));
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("the TLS certificate ", cert_path, " has expired"));
  }
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) > 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("the TLS certificate ", cert_path, " is not valid yet"));
  }
  std::unique_ptr<EVP_PKEY, KeyDeleter> key(
      PEM_read_bio_PrivateKey(Bio(key_pem).get(), nullptr, nullptr, nullptr));
  if (key == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("the TLS key ", key_path, " is not an unencrypted PEM private key"));
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    return absl::InvalidArgumentError(absl::StrCat("the TLS key ", key_path,
                                                   " does not belong to the certificate ",
                                                   cert_path));
  }
  return absl::OkStatus();
}

// "127.0.0.1:50051", "localhost:0", "[::1]:9", "unix:/run/x": only this
// machine can connect.
bool IsLoopback(const std::string& listen) {
  if (absl::StartsWith(listen, "unix:")) return true;
  std::string host = listen;
  if (absl::StartsWith(host, "[")) {
    host = host.substr(1, host.find(']') == std::string::npos ? 0 : host.find(']') - 1);
  } else if (const size_t colon = host.rfind(':'); colon != std::string::npos) {
    host = host.substr(0, colon);
  }
  return host == "localhost" || host == "::1" || absl::StartsWith(host, "127.");
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(
    const config::ServerConfig& config) {
  const bool tls = !config.tls_cert().empty() || !config.tls_key().empty();
  if (!tls) {
    if (!config.tls_client_ca().empty()) {
      return absl::InvalidArgumentError("--tls-client-ca needs --tls-cert and --tls-key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (config.tls_cert().empty() || config.tls_key().empty()) {
    return absl::InvalidArgumentError("TLS needs both --tls-cert and --tls-key");
  }
  ASSIGN_OR_RETURN(std::string cert, ReadPem(config.tls_cert(), "TLS certificate"));
  ASSIGN_OR_RETURN(std::string key, ReadPem(config.tls_key(), "TLS key"));
  RETURN_IF_ERROR(CheckCertificateAndKey(config.tls_cert(), cert, config.tls_key(), key));
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({key, cert});
  if (!config.tls_client_ca().empty()) {
    ASSIGN_OR_RETURN(options.pem_root_certs, ReadPem(config.tls_client_ca(), "TLS client CA"));
    std::unique_ptr<X509, X509Deleter> ca(
        PEM_read_bio_X509(Bio(options.pem_root_certs).get(), nullptr, nullptr, nullptr));
    if (ca == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("the TLS client CA ",
                                                     config.tls_client_ca(),
                                                     " is not a PEM certificate"));
    }
    options.client_certificate_request =
        GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

}  // namespace

struct HyselamServer::Parts {
  std::unique_ptr<core::Metrics> metrics;
  std::unique_ptr<storage::Store> store;
  std::unique_ptr<core::MapRegistry> maps;
  std::unique_ptr<core::RobotRegistry> robots;
  std::unique_ptr<core::EventHub> events;
  std::unique_ptr<core::LocalizationRegistry> localization;
  std::unique_ptr<core::ObjectDictionary> dictionary;
  std::unique_ptr<Authorizer> authorizer;
  std::unique_ptr<MapServiceImpl> map_service;
  std::unique_ptr<PlaceServiceImpl> place_service;
  std::unique_ptr<RobotServiceImpl> robot_service;
  std::unique_ptr<ConversationServiceImpl> conversation_service;
  std::unique_ptr<ObjectServiceImpl> object_service;
  std::unique_ptr<LocalizationServiceImpl> localization_service;
  std::unique_ptr<http::HttpGateway> http;
};

absl::StatusOr<std::unique_ptr<HyselamServer>> HyselamServer::Start(
    config::ServerConfig config) {
  LogLevel level;
  if (!ParseLogLevel(config.log_level(), &level)) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown log level '", config.log_level(), "'"));
  }
  SetLogLevel(level);
  std::unique_ptr<HyselamServer> server(new HyselamServer());
  server->parts_ = std::make_unique<Parts>();
  Parts& parts = *server->parts_;

  // Security first: a server that would be open to the network is not
  // started at all.
  ASSIGN_OR_RETURN(std::shared_ptr<grpc::ServerCredentials> credentials, Credentials(config));
  const bool tls = !config.tls_cert().empty();
  if (config.tokens_file().empty()) {
    parts.authorizer = std::make_unique<Authorizer>();
  } else {
    ASSIGN_OR_RETURN(TokenTable tokens, TokenTable::Load(config.tokens_file()));
    LOG_INFO << "tokens: " << tokens.size() << " from " << config.tokens_file();
    parts.authorizer = std::make_unique<Authorizer>(config.tokens_file(), std::move(tokens));
  }
  std::string http_address;  // as it will be bound ("8080" is loopback)
  if (!config.http_listen().empty()) {
    ASSIGN_OR_RETURN(auto host_port, http::SplitHostPort(config.http_listen()));
    http_address = host_port.first.find(':') != std::string::npos
                       ? absl::StrCat("[", host_port.first, "]:", host_port.second)
                       : absl::StrCat(host_port.first, ":", host_port.second);
  }
  for (const std::string& address : {config.listen(), http_address}) {
    if (address.empty() || IsLoopback(address) || (tls && parts.authorizer->enabled())) continue;
    if (!config.insecure()) {
      return absl::FailedPreconditionError(absl::StrCat(
          "refusing to serve ", address,
          " (not loopback) without TLS and tokens: give --tls-cert, --tls-key and --tokens, "
          "or --insecure to accept the risk"));
    }
    LOG_WARNING << "INSECURE: serving " << address << " without "
                << (tls ? "tokens" : parts.authorizer->enabled() ? "TLS" : "TLS or tokens")
                << ": anyone who can reach this port can read"
                << (address == http_address ? "" : " and change") << " every map";
  }

  const std::filesystem::path db_path(config.db());
  if (db_path.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(db_path.parent_path(), error);
  }
  ASSIGN_OR_RETURN(parts.store, storage::OpenSqliteStore(config.db()));
  // Calls are counted only when someone can scrape them.
  if (!config.http_listen().empty()) parts.metrics = std::make_unique<core::Metrics>();
  parts.maps = std::make_unique<core::MapRegistry>(parts.store.get(), parts.metrics.get());
  RETURN_IF_ERROR(parts.maps->LoadAll());
  parts.robots = std::make_unique<core::RobotRegistry>(parts.store.get(), parts.maps.get());
  RETURN_IF_ERROR(parts.robots->LoadAll());
  parts.events = std::make_unique<core::EventHub>(config.limits().watch_buffer());
  parts.events->Attach(parts.maps.get(), parts.robots.get());
  // The history Watch replays: the last `watch_history` changes per map
  // (merges older than that can no longer be undone either).
  const int64_t history = config.limits().watch_history();
  storage::Store* store = parts.store.get();
  parts.maps->AddListener([store, history](const core::SnapshotPtr& snapshot,
                                           const v1::MapDelta& delta) {
    constexpr int64_t kTrimEvery = 64;
    if (delta.version() % kTrimEvery == 0 && delta.version() > history) {
      absl::Status trimmed = store->TrimChanges(snapshot->id(), delta.version() - history);
      if (!trimmed.ok()) {
        LOG_WARNING << "trimming the history failed: " << trimmed;
      }
    }
  });
  ASSIGN_OR_RETURN(parts.localization,
                   core::LocalizationRegistry::Create(
                       parts.store.get(), localization::WithDefaults(config.localization())));
  parts.dictionary = std::make_unique<core::ObjectDictionary>(parts.store.get());

  server->context_ = std::make_unique<core::ServerContext>();
  core::ServerContext& context = *server->context_;
  context.config = config;
  context.maps = parts.maps.get();
  context.robots = parts.robots.get();
  context.events = parts.events.get();
  context.localization = parts.localization.get();
  context.dictionary = parts.dictionary.get();
  context.metrics = parts.metrics.get();

  parts.map_service = std::make_unique<MapServiceImpl>(&context, parts.authorizer.get());
  parts.place_service = std::make_unique<PlaceServiceImpl>(&context, parts.authorizer.get());
  parts.robot_service = std::make_unique<RobotServiceImpl>(&context, parts.authorizer.get());
  parts.conversation_service = std::make_unique<ConversationServiceImpl>(&context, parts.authorizer.get());
  parts.object_service = std::make_unique<ObjectServiceImpl>(&context, parts.authorizer.get());
  parts.localization_service = std::make_unique<LocalizationServiceImpl>(&context, parts.authorizer.get());

  grpc::EnableDefaultHealthCheckService(true);
  if (config.reflection()) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen(), credentials, &server->port_);
  const int max_message = static_cast<int>(config.limits().max_message_bytes());
  builder.SetMaxReceiveMessageSize(max_message);
  builder.SetMaxSendMessageSize(max_message);
  builder.RegisterService(parts.map_service.get());
  builder.RegisterService(parts.place_service.get());
  builder.RegisterService(parts.robot_service.get());
  builder.RegisterService(parts.conversation_service.get());
  builder.RegisterService(parts.object_service.get());
  builder.RegisterService(parts.localization_service.get());
  server->server_ = builder.BuildAndStart();
  if (server->server_ == nullptr || server->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", config.listen()));
  }
  if (!config.http_listen().empty()) {
    const Authorizer* authorizer = parts.authorizer.get();
    ASSIGN_OR_RETURN(
        parts.http,
        http::HttpGateway::Start(&context, [authorizer](std::optional<absl::string_view> header,
                                                        absl::string_view rpc) {
          return authorizer->CheckHeader(header, rpc).status();
        }));
  }
  server->StartMaintenance();
  server->server_->GetHealthCheckService()->SetServingStatus(true);
  LOG_INFO << "hyselamd serving on port " << server->port_ << (tls ? " (TLS)" : "")
           << (parts.authorizer->enabled() ? " with tokens" : "") << ", database "
           << config.db();
  return server;
}

int HyselamServer::http_port() const {
  return parts_->http != nullptr ? parts_->http->port() : 0;
}

absl::Status HyselamServer::ReloadTokens() { return parts_->authorizer->Reload(); }

void HyselamServer::StartMaintenance() {
  maintenance_ = std::thread([this] {
    const int64_t retention_nanos =
        int64_t{context_->config.limits().visit_retention_days()} * 24 * 3600 * 1'000'000'000;
    std::unique_lock<std::mutex> lock(maintenance_mutex_);
    while (!stopping_) {
      const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
      absl::Status pruned = parts_->store->PruneVisits(now - retention_nanos);
      if (!pruned.ok()) {
        LOG_WARNING << "pruning old visits failed: " << pruned;
      }
      maintenance_wake_.wait_for(lock, std::chrono::minutes(10), [this] { return stopping_; });
    }
  });
}

void HyselamServer::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  {
    std::lock_guard<std::mutex> lock(maintenance_mutex_);
    stopping_ = true;
  }
  maintenance_wake_.notify_all();
  if (maintenance_.joinable()) maintenance_.join();
  server_->GetHealthCheckService()->SetServingStatus(false);
  if (parts_->http != nullptr) parts_->http->Stop();
  const auto grace = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(context_->config.shutdown_grace_seconds()));
  server_->Shutdown(std::chrono::system_clock::now() + grace);
  server_->Wait();
  // Registries before the store they write to.
  parts_->localization.reset();
  parts_->robots.reset();
  parts_->maps.reset();
  parts_->events.reset();
  parts_->store.reset();
  LOG_INFO << "hyselamd stopped";
}

HyselamServer::~HyselamServer() {
  if (server_ != nullptr) Shutdown();
}

}  // namespace hyselam::service
