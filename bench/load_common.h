// What the load benchmarks share: how their clients connect, the map they
// query and the robots that report poses on it.
#ifndef HYSELAM_BENCH_LOAD_COMMON_H_
#define HYSELAM_BENCH_LOAD_COMMON_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <string>

namespace hyselam::bench {

// How every client of this run connects: plaintext, or TLS with a token.
extern std::shared_ptr<grpc::ChannelCredentials> g_credentials;
extern std::string g_token;

// Adds the token, if any, to a call.
void Authorize(grpc::ClientContext* context);

// True for OK; otherwise prints what failed and returns false.
bool Check(const grpc::Status& status, const char* what);

// A map of `places` rooms, 4 m squares on a grid, on the server at
// `server_address`.
bool BuildMap(const std::string& server_address, const std::string& map_name,
              int places);

// One robot reporting random poses within [0, extent)^2 on `map_name` at
// `rate` Hz until `stop`, each pose stamped with the time it is sent.
void DriveRobot(const std::string& address, const std::string& map_name,
                int robot, double rate, double extent,
                const std::atomic<bool>& stop, std::atomic<int64_t>* sent,
                std::atomic<int64_t>* failed);

}  // namespace hyselam::bench

#endif  // HYSELAM_BENCH_LOAD_COMMON_H_
