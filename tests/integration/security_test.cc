// TLS and tokens on a real server on 127.0.0.1:0: certificates made in
// code, a tokens file on disk, clients with and without the right token,
// role and certificate; refusals at start; the daemon and the CLI with
// their flags, the audit log and SIGHUP.

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "hyselam/v1/conversation_service.grpc.pb.h"
#include "hyselam/v1/map_service.grpc.pb.h"
#include "hyselam/v1/robot_service.grpc.pb.h"
#include "server/core/options.h"
#include "server/service/auth.h"
#include "server/service/server.h"
#include "tests/testing/certificates.h"
#include "tests/testing/process.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {
namespace {

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string TokenLine(const std::string& token, const std::string& subject,
                      const std::string& role) {
  return "sha256:" + service::Sha256Hex(token) + " " + subject + " " + role + "\n";
}

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_cert_ = MakeCertificate({});
    Write(dir_.File("server.crt"), server_cert_.cert_pem);
    Write(dir_.File("server.key"), server_cert_.key_pem);
    Write(dir_.File("tokens"), "# test tokens\n" + TokenLine("robot-secret", "r1", "robot") +
                                   TokenLine("chat-secret", "bridge", "chat") +
                                   TokenLine("planner-secret", "planner", "planner") +
                                   TokenLine("operator-secret", "ops", "operator"));
  }

  config::ServerConfig Config() const {
    config::ServerConfig config;
    config.set_listen("127.0.0.1:0");
    config.set_db(dir_.File("h.db"));
    config.set_log_level("error");
    config.set_tls_cert(dir_.File("server.crt"));
    config.set_tls_key(dir_.File("server.key"));
    config.set_tokens_file(dir_.File("tokens"));
    return core::WithDefaults(config);
  }

  std::shared_ptr<grpc::Channel> Channel(int port, const Certificate* client = nullptr) const {
    grpc::SslCredentialsOptions options;
    options.pem_root_certs = server_cert_.cert_pem;
    if (client != nullptr) {
      options.pem_private_key = client->key_pem;
      options.pem_cert_chain = client->cert_pem;
    }
    return grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::SslCredentials(options));
  }

  static grpc::StatusCode ListMaps(const std::shared_ptr<grpc::Channel>& channel,
                                   const std::string& authorization) {
    auto maps = v1::MapService::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    if (!authorization.empty()) context.AddMetadata("authorization", authorization);
    v1::ListMapsResponse response;
    return maps->ListMaps(&context, v1::ListMapsRequest(), &response).error_code();
  }

  TempDir dir_;
  Certificate server_cert_;
};

TEST_F(SecurityTest, TokensAndRolesDecideWhoMayCallWhat) {
  auto server = service::HyselamServer::Start(Config());
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = Channel((*server)->port());

  EXPECT_EQ(ListMaps(channel, ""), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ListMaps(channel, "Bearer"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ListMaps(channel, "Basic b3BzOnB3"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ListMaps(channel, "Bearer {not a token}"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ListMaps(channel, "Bearer wrong-secret"), grpc::StatusCode::UNAUTHENTICATED);
  for (const char* token : {"robot-secret", "chat-secret", "planner-secret", "operator-secret"}) {
    EXPECT_EQ(ListMaps(channel, std::string("Bearer ") + token), grpc::StatusCode::OK) << token;
  }

  auto maps = v1::MapService::NewStub(channel);
  auto create = [&](const std::string& token, const std::string& name) {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer " + token);
    v1::CreateMapRequest request;
    request.set_name(name);
    v1::CreateMapResponse response;
    return maps->CreateMap(&context, request, &response);
  };
  grpc::Status denied = create("robot-secret", "by-robot");
  EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(denied.error_message().find("'r1' (robot) may not call CreateMap"), std::string::npos)
      << denied.error_message();
  ASSERT_TRUE(create("operator-secret", "office").ok());

  auto conversation = v1::ConversationService::NewStub(channel);
  auto converse = [&](const std::string& token) {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer " + token);
    v1::ConverseRequest request;
    request.set_map("office");
    request.set_text("Hello robot!");
    v1::ConverseResponse response;
    return conversation->Converse(&context, request, &response).error_code();
  };
  EXPECT_EQ(converse("planner-secret"), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(converse("robot-secret"), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(converse("chat-secret"), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(converse("chat-secret"), grpc::StatusCode::UNAUTHENTICATED);

  auto robots = v1::RobotService::NewStub(channel);
  auto report = [&](const std::string& token) {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer " + token);
    v1::ReportPoseRequest request;
    request.set_robot("r1");
    request.set_map("office");
    v1::ReportPoseResponse response;
    return robots->ReportPose(&context, request, &response).error_code();
  };
  EXPECT_EQ(report("planner-secret"), grpc::StatusCode::PERMISSION_DENIED);
  const grpc::StatusCode robot_report = report("robot-secret");
  EXPECT_NE(robot_report, grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(robot_report, grpc::StatusCode::UNAUTHENTICATED);

  // The operator deletes; a planner may not.
  auto remove = [&](const std::string& token) {
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer " + token);
    v1::DeleteMapRequest request;
    request.set_map("office");
    v1::DeleteMapResponse response;
    return maps->DeleteMap(&context, request, &response).error_code();
  };
  EXPECT_EQ(remove("planner-secret"), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(remove("operator-secret"), grpc::StatusCode::OK);

  // A plaintext client does not get through a TLS port.
  auto plain = grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                   grpc::InsecureChannelCredentials());
  EXPECT_EQ(ListMaps(plain, "Bearer operator-secret"), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, ReloadingTokensTakesEffectAndABadFileKeepsTheOldOnes) {
  auto server = service::HyselamServer::Start(Config());
  ASSERT_TRUE(server.ok()) << server.status();
  auto channel = Channel((*server)->port());
  ASSERT_EQ(ListMaps(channel, "Bearer robot-secret"), grpc::StatusCode::OK);

  Write(dir_.File("tokens"), TokenLine("robot-secret-2", "r1", "robot"));
  ASSERT_TRUE((*server)->ReloadTokens().ok());
  EXPECT_EQ(ListMaps(channel, "Bearer robot-secret"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(ListMaps(channel, "Bearer robot-secret-2"), grpc::StatusCode::OK);

  Write(dir_.File("tokens"), TokenLine("x", "a", "robot") + TokenLine("x", "b", "robot"));
  const absl::Status bad = (*server)->ReloadTokens();
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.message().find("tokens:2"), std::string::npos) << bad;
  EXPECT_EQ(ListMaps(channel, "Bearer robot-secret-2"), grpc::StatusCode::OK);
}

TEST_F(SecurityTest, ClientCertificatesAreRequiredWhenAClientCaIsGiven) {
  CertificateSpec ca_spec;
  ca_spec.common_name = "hyselam test CA";
  ca_spec.is_ca = true;
  ca_spec.loopback_names = false;
  const Certificate ca = MakeCertificate(ca_spec);
  CertificateSpec client_spec;
  client_spec.common_name = "robot r1";
  client_spec.loopback_names = false;
  const Certificate client = MakeCertificate(client_spec, &ca);
  const Certificate stranger = MakeCertificate(client_spec);
  Write(dir_.File("ca.crt"), ca.cert_pem);
  config::ServerConfig config = Config();
  config.set_tls_client_ca(dir_.File("ca.crt"));
  auto server = service::HyselamServer::Start(config);
  ASSERT_TRUE(server.ok()) << server.status();
  const int port = (*server)->port();
  EXPECT_EQ(ListMaps(Channel(port, &client), "Bearer planner-secret"), grpc::StatusCode::OK);
  EXPECT_EQ(ListMaps(Channel(port), "Bearer planner-secret"), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(ListMaps(Channel(port, &stranger), "Bearer planner-secret"),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, BadSecuritySettingsStopTheStartWithTheFileNamed) {
  auto refused = [](const config::ServerConfig& config) {
    auto server = service::HyselamServer::Start(config);
    return server.ok() ? absl::OkStatus() : server.status();
  };
  // Beyond loopback: TLS and tokens, or --insecure.
  config::ServerConfig open = Config();
  open.set_listen("0.0.0.0:0");
  open.clear_tls_cert();
  open.clear_tls_key();
  absl::Status status = refused(open);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(status.message().find("--insecure"), std::string::npos) << status;
  open.set_insecure(true);
  EXPECT_TRUE(refused(open).ok());
  config::ServerConfig secured = Config();
  secured.set_listen("0.0.0.0:0");
  EXPECT_TRUE(refused(secured).ok());

  CertificateSpec expired_spec;
  expired_spec.valid_from_days = -30;
  expired_spec.valid_until_days = -1;
  const Certificate expired = MakeCertificate(expired_spec);
  Write(dir_.File("expired.crt"), expired.cert_pem);
  Write(dir_.File("expired.key"), expired.key_pem);
  Write(dir_.File("garbage.crt"), "-----BEGIN CERTIFICATE-----\nnot base64\n");
  const Certificate other = MakeCertificate({});
  Write(dir_.File("other.key"), other.key_pem);
  struct Case {
    std::string cert, key, says;
    absl::StatusCode code;
  };
  for (const Case& c : std::vector<Case>{
           {dir_.File("expired.crt"), dir_.File("expired.key"), "expired.crt has expired",
            absl::StatusCode::kInvalidArgument},
           {dir_.File("garbage.crt"), dir_.File("server.key"),
            "garbage.crt is not a PEM certificate", absl::StatusCode::kInvalidArgument},
           {dir_.File("server.crt"), dir_.File("other.key"), "other.key does not belong",
            absl::StatusCode::kInvalidArgument},
           {dir_.File("server.crt"), dir_.File("server.crt"), "server.crt is not an unencrypted",
            absl::StatusCode::kInvalidArgument},
           {dir_.File("missing.crt"), dir_.File("server.key"), "missing.crt",
            absl::StatusCode::kNotFound},
           {dir_.File("server.crt"), "", "both --tls-cert and --tls-key",
            absl::StatusCode::kInvalidArgument},
       }) {
    config::ServerConfig config = Config();
    config.set_tls_cert(c.cert);
    config.set_tls_key(c.key);
    status = refused(config);
    EXPECT_EQ(status.code(), c.code) << c.says << ": " << status;
    EXPECT_NE(status.message().find(c.says), std::string::npos) << status;
  }

  Write(dir_.File("bad-tokens"), TokenLine("a", "r1", "robot") + "sha256:" +
                                     service::Sha256Hex("b") + " r2 admin\n");
  config::ServerConfig config = Config();
  config.set_tokens_file(dir_.File("bad-tokens"));
  status = refused(config);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("bad-tokens:2: unknown role 'admin'"), std::string::npos)
      << status;
}

TEST_F(SecurityTest, TheDaemonAndTheCliWithTlsAndTokens) {
  Write(dir_.File("operator.token"), "operator-secret\n");
  Write(dir_.File("robot.token"), "robot-secret\n");
  Daemon daemon(dir_.File("d.db"), dir_.path(),
                {"--tls-cert", dir_.File("server.crt"), "--tls-key", dir_.File("server.key"),
                 "--tokens", dir_.File("tokens")});
  const std::string tls_root = "--tls-root=" + dir_.File("server.crt");
  RunResult made = Cli(daemon, {tls_root, "--token-file", dir_.File("operator.token"), "map",
                                "create", "office"});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  RunResult listed =
      Cli(daemon, {tls_root, "--token-file", dir_.File("robot.token"), "map", "list"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_NE(listed.out.find("office"), std::string::npos);
  RunResult denied = Cli(daemon, {tls_root, "--token", "robot-secret", "map", "create", "lab"});
  EXPECT_NE(denied.exit_code, 0);
  EXPECT_NE(denied.err.find("PERMISSION_DENIED"), std::string::npos) << denied.err;
  RunResult anonymous = Cli(daemon, {tls_root, "map", "list"});
  EXPECT_NE(anonymous.exit_code, 0);
  EXPECT_NE(anonymous.err.find("UNAUTHENTICATED"), std::string::npos) << anonymous.err;
  RunResult forged = Cli(daemon, {tls_root, "--token", "forged-token-value", "map", "list"});
  EXPECT_NE(forged.exit_code, 0);

  // SIGHUP: the robot's token is replaced.
  Write(dir_.File("tokens"), TokenLine("operator-secret", "ops", "operator") +
                                 TokenLine("robot-secret-2", "r1", "robot"));
  daemon.Signal(SIGHUP);
  bool reloaded = false;
  for (int i = 0; i < 100 && !reloaded; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reloaded = daemon.Log().find("tokens reloaded") != std::string::npos;
  }
  ASSERT_TRUE(reloaded) << daemon.Log();
  EXPECT_NE(Cli(daemon, {tls_root, "--token", "robot-secret", "map", "list"}).exit_code, 0);
  EXPECT_EQ(Cli(daemon, {tls_root, "--token", "robot-secret-2", "map", "list"}).exit_code, 0);

  const std::string log = daemon.Log();
  EXPECT_NE(log.find("audit: ops (operator) CreateMap: ok"), std::string::npos) << log;
  EXPECT_NE(log.find("'r1' (robot) may not call CreateMap"), std::string::npos) << log;
  for (const char* secret : {"operator-secret", "robot-secret", "forged-token-value"}) {
    EXPECT_EQ(log.find(secret), std::string::npos) << "the log shows a token: " << secret;
  }
  EXPECT_EQ(daemon.Stop(), 0);
}

TEST_F(SecurityTest, AnInsecureDaemonBeyondLoopbackWarnsOnStart) {
  // Refused without --insecure: the daemon exits at start with the reason.
  RunResult refused = hyselam::testing::Run({DaemonPath(), "--listen", "0.0.0.0:0", "--db", dir_.File("x.db")}, 30);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("without TLS and tokens"), std::string::npos) << refused.err;
  // With --insecure it serves, and says so.
  Daemon daemon(dir_.File("y.db"), dir_.path(), {"--listen", "0.0.0.0:0", "--insecure"});
  EXPECT_EQ(Cli(daemon, {"map", "list"}).exit_code, 0);
  EXPECT_NE(daemon.Log().find("INSECURE: serving 0.0.0.0:0 without TLS or tokens"),
            std::string::npos)
      << daemon.Log();
}

}  // namespace
}  // namespace hyselam::testing
