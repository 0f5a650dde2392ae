// The round trip of one query from C++, as the CLI makes it: one channel,
// PlaceAt called N times in a row; prints the median and p99 in
// microseconds. Used by bench/python_client.py as the baseline of the
// Python client (process start-up excluded on both sides).
//
//   query_roundtrip --server ADDR --map MAP --x X --y Y [--calls N]

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/flags.h"
#include "hyselam/v1/place_service.grpc.pb.h"

int main(int argc, char** argv) {
  std::string server = "127.0.0.1:50051", map;
  double x = 0, y = 0;
  int calls = 2000;
  if (!hyselam::bench::CheckFlags(argc, argv, {"--server", "--map", "--x", "--y", "--calls"},
                                   "query_roundtrip [--server HOST:PORT] [--map ID] [--x X] [--y Y] [--calls N]")) {
    return 2;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--server") server = argv[i + 1];
    else if (flag == "--map") map = argv[i + 1];
    else if (flag == "--x") x = std::atof(argv[i + 1]);
    else if (flag == "--y") y = std::atof(argv[i + 1]);
    else if (flag == "--calls") calls = std::max(10, std::atoi(argv[i + 1]));
  }
  auto stub = hyselam::v1::PlaceService::NewStub(
      grpc::CreateChannel(server, grpc::InsecureChannelCredentials()));
  std::vector<double> micros;
  for (int i = 0; i < calls + 50; ++i) {
    grpc::ClientContext context;
    hyselam::v1::PlaceAtRequest request;
    request.set_map(map);
    request.set_x(x);
    request.set_y(y);
    hyselam::v1::PlaceAtResponse response;
    const auto start = std::chrono::steady_clock::now();
    const grpc::Status status = stub->PlaceAt(&context, request, &response);
    const auto end = std::chrono::steady_clock::now();
    if (!status.ok()) {
      std::fprintf(stderr, "PlaceAt failed: %s\n", status.error_message().c_str());
      return 1;
    }
    if (i >= 50) micros.push_back(std::chrono::duration<double, std::micro>(end - start).count());
  }
  std::sort(micros.begin(), micros.end());
  std::printf("%.1f %.1f\n", micros[micros.size() / 2], micros[micros.size() * 99 / 100]);
  return 0;
}
