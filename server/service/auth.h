// Who may call what: bearer tokens with roles, checked once per call.
//
// A tokens file holds one token per line, stored hashed:
//
//   # comments and blank lines are ignored
//   sha256:<64 hex digits of SHA-256(token)> SUBJECT ROLE
//
// ROLE is robot, chat, planner or operator. `hyselamd --new-token SUBJECT
// ROLE` makes a token and prints the line to add. Clients send the token
// as "authorization: Bearer TOKEN".
#ifndef HYSELAM_SERVER_SERVICE_AUTH_H_
#define HYSELAM_SERVER_SERVICE_AUTH_H_

#include <grpcpp/server_context.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace hyselam::service {

enum class Role { kRobot, kChat, kPlanner, kOperator };

const char* RoleName(Role role);

// Whether `role` may call the RPC named `rpc` ("ReportPose", "DeleteMap").
// Robots report poses and signatures and read; chat front ends converse
// and read; planners read and watch; operators do everything. An RPC the
// table does not know is for operators only.
bool RoleMayCall(Role role, absl::string_view rpc);

// Whether `rpc` only reads (every role may call it).
bool IsReadRpc(absl::string_view rpc);

struct Principal {
  std::string subject;
  Role role = Role::kOperator;
};

// Lower-case hex SHA-256 of `text`.
std::string Sha256Hex(absl::string_view text);

// A fresh random token (43 characters of base64url, 256 bits).
absl::StatusOr<std::string> NewToken();

class TokenTable {
 public:
  // Reads the file format above. A bad line (syntax, an unknown role, a
  // duplicate token or subject) is an INVALID_ARGUMENT naming `source` and
  // the line number.
  static absl::StatusOr<TokenTable> Parse(absl::string_view text, absl::string_view source);
  static absl::StatusOr<TokenTable> Load(const std::string& path);

  // The principal of `token`, or nullptr.
  const Principal* Find(absl::string_view token) const;
  size_t size() const { return by_hash_.size(); }

 private:
  std::map<std::string, Principal> by_hash_;
};

// Checks each call's token against the current table. Without a tokens
// file every caller is the local operator (the embedded default, for a
// server on loopback).
class Authorizer {
 public:
  // No tokens: everyone is an operator.
  Authorizer() = default;
  explicit Authorizer(std::string tokens_path, TokenTable table);

  bool enabled() const { return !tokens_path_.empty(); }

  // Reads the tokens file again (on SIGHUP). On an error the table in use
  // stays and the error is returned.
  absl::Status Reload();

  // UNAUTHENTICATED for a missing, malformed or unknown token (the token
  // itself is never logged or echoed), PERMISSION_DENIED for a role that
  // may not call `rpc`.
  absl::StatusOr<Principal> Check(const grpc::ServerContext& call, absl::string_view rpc) const;
  // The same for a caller that is not gRPC (the HTTP port): `authorization`
  // is the header's value, nullopt when there was none.
  absl::StatusOr<Principal> CheckHeader(std::optional<absl::string_view> authorization,
                                        absl::string_view rpc) const;

 private:
  std::string tokens_path_;
  mutable std::mutex mutex_;
  std::shared_ptr<const TokenTable> table_;  // GUARDED_BY(mutex_)
};

}  // namespace hyselam::service

#endif  // HYSELAM_SERVER_SERVICE_AUTH_H_
