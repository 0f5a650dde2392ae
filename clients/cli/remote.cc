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
    channel_ = grpc::CreateCustomChannel(server_, grpc::InsecureChannelCredentials(),
                                         arguments);
  }
  return channel_;
}

std::unique_ptr<grpc::ClientContext> Cli::Context(double seconds) const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (seconds > 0) {
    context->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
  }
  return context;
}

int Cli::Fail(const grpc::Status& status) const {
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE) {
    std::cerr << "error: cannot reach the server at " << server_ << ": "
              << status.error_message() << "\n";
  } else if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    std::cerr << "error: the server did not answer in time\n";
  } else {
    std::cerr << "error: " << status.error_message() << "\n";
  }
  return kFailed;
}

}  // namespace hyselam::cli
