// The parts of the CLI that talk to the server: only hyselam-client links
// gRPC, so that the offline commands of hyselam start fast.

#include <chrono>
#include <iostream>

#include "clients/cli/cli.h"

namespace hyselam::cli {

std::shared_ptr<grpc::Channel> Cli::channel() {
  if (channel_ == nullptr) {
    grpc::ChannelArguments arguments;
    arguments.SetMaxReceiveMessageSize(256 << 20);
    arguments.SetMaxSendMessageSize(256 << 20);
    std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
    if (!connection_.tls_root.empty()) {
      grpc::SslCredentialsOptions options;
      if (!ReadFile(connection_.tls_root, &options.pem_root_certs)) {
        std::cerr << "error: cannot read the TLS root " << connection_.tls_root << "\n";
      }
      credentials = grpc::SslCredentials(options);
    }
    channel_ = grpc::CreateCustomChannel(connection_.server, credentials, arguments);
    // Calls fail fast when the channel is not connected; a first connection
    // attempt can fail on a busy machine, so give it a few seconds (and its
    // retry) before the first call. A server that is down still gets the
    // "cannot reach the server" error, after this wait.
    channel_->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(3));
  }
  return channel_;
}

std::unique_ptr<grpc::ClientContext> Cli::Context(double seconds) const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (!connection_.token.empty()) context->AddMetadata("authorization", "Bearer " + connection_.token);
  if (seconds > 0) {
    context->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
  }
  return context;
}

namespace {

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "UNKNOWN";
  }
}

}  // namespace

int Cli::Fail(const grpc::Status& status) const {
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE) {
    std::cerr << "error: cannot reach the server at " << connection_.server << ": "
              << status.error_message() << "\n";
  } else if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    std::cerr << "error: the server did not answer in time\n";
  } else {
    std::cerr << "error: " << status.error_message() << " (" << CodeName(status.error_code())
              << ")\n";
  }
  return kFailed;
}

}  // namespace hyselam::cli
