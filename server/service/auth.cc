#include "server/service/auth.h"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace hyselam::service {
namespace {

// What every role may call: reading maps, places, robots and objects.
const std::set<std::string, std::less<>>& ReadRpcs() {
  static const auto* rpcs = new std::set<std::string, std::less<>>{
      "ListMaps",      "GetMap",       "GetTopology",  "RenderMap",      "DownloadGridmap",
      "GetPlace",      "ListPlaces",   "FindPlaces",   "PlaceAt",        "Neighbours",
      "Route",         "ListUnnamed",  "GetRobot",     "ListRobots",     "ListVisits",
      "WhereWas",      "RobotsInPlace", "GetObject",   "ListObjects",    "LocateObject",
      "ObjectsNear",   "ListDictionary", "GetClassifier", "ListDescriptions", "Parse"};
  return *rpcs;
}

const std::set<std::string, std::less<>>& RpcsOf(Role role) {
  static const auto* robot = new std::set<std::string, std::less<>>{
      "RegisterRobot", "ReportPose", "StreamPoses", "AddSignature", "Classify"};
  // A chat bridge also names the place a robot asked about ("AddName").
  static const auto* chat = new std::set<std::string, std::less<>>{"Converse", "Watch", "AddName"};
  static const auto* planner = new std::set<std::string, std::less<>>{"Watch"};
  static const auto* none = new std::set<std::string, std::less<>>{};
  switch (role) {
    case Role::kRobot: return *robot;
    case Role::kChat: return *chat;
    case Role::kPlanner: return *planner;
    case Role::kOperator: return *none;
  }
  return *none;
}

bool ParseRole(absl::string_view name, Role* role) {
  for (Role r : {Role::kRobot, Role::kChat, Role::kPlanner, Role::kOperator}) {
    if (name == RoleName(r)) {
      *role = r;
      return true;
    }
  }
  return false;
}

bool IsLowerHex(absl::string_view s) {
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace

const char* RoleName(Role role) {
  switch (role) {
    case Role::kRobot: return "robot";
    case Role::kChat: return "chat";
    case Role::kPlanner: return "planner";
    case Role::kOperator: return "operator";
  }
  return "?";
}

bool IsReadRpc(absl::string_view rpc) { return ReadRpcs().count(rpc) > 0; }

bool RoleMayCall(Role role, absl::string_view rpc) {
  if (role == Role::kOperator) return true;
  if (ReadRpcs().count(rpc) > 0) return true;
  return RpcsOf(role).count(rpc) > 0;
}

std::string Sha256Hex(absl::string_view text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(text.data(), text.size(), digest, &length, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out.push_back(kHex[digest[i] >> 4]);
    out.push_back(kHex[digest[i] & 15]);
  }
  return out;
}

absl::StatusOr<std::string> NewToken() {
  unsigned char bytes[32];
  if (RAND_bytes(bytes, sizeof bytes) != 1) {
    return absl::InternalError("no random bytes for a token");
  }
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string token;
  uint32_t buffer = 0;
  int bits = 0;
  for (unsigned char b : bytes) {
    buffer = (buffer << 8) | b;
    bits += 8;
    while (bits >= 6) {
      token.push_back(kAlphabet[(buffer >> (bits - 6)) & 63]);
      bits -= 6;
    }
  }
  if (bits > 0) token.push_back(kAlphabet[(buffer << (6 - bits)) & 63]);
  return token;
}

absl::StatusOr<TokenTable> TokenTable::Parse(absl::string_view text, absl::string_view source) {
  TokenTable table;
  std::set<std::string> subjects;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line[0] == '#') continue;
    auto bad = [&](absl::string_view why) {
      return absl::InvalidArgumentError(absl::StrCat(source, ":", number, ": ", why));
    };
    std::vector<absl::string_view> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (fields.size() != 3) {
      return bad("expected \"sha256:<hex> SUBJECT ROLE\"");
    }
    if (!absl::StartsWith(fields[0], "sha256:")) {
      return bad("the token must be stored hashed, as sha256:<64 hex digits>");
    }
    const std::string hash = absl::AsciiStrToLower(fields[0].substr(7));
    if (hash.size() != 64 || !IsLowerHex(hash)) {
      return bad("a SHA-256 hash has 64 hex digits");
    }
    Principal principal;
    principal.subject = std::string(fields[1]);
    if (!ParseRole(fields[2], &principal.role)) {
      return bad(absl::StrCat("unknown role '", fields[2],
                              "' (robot, chat, planner or operator)"));
    }
    if (table.by_hash_.count(hash) > 0) return bad("the same token is listed twice");
    if (!subjects.insert(principal.subject).second) {
      return bad(absl::StrCat("subject '", principal.subject, "' has a token already"));
    }
    table.by_hash_.emplace(hash, std::move(principal));
  }
  return table;
}

absl::StatusOr<TokenTable> TokenTable::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read the tokens file ", path));
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

const Principal* TokenTable::Find(absl::string_view token) const {
  auto it = by_hash_.find(Sha256Hex(token));
  return it == by_hash_.end() ? nullptr : &it->second;
}

Authorizer::Authorizer(std::string tokens_path, TokenTable table)
    : tokens_path_(std::move(tokens_path)),
      table_(std::make_shared<const TokenTable>(std::move(table))) {}

absl::Status Authorizer::Reload() {
  if (!enabled()) return absl::OkStatus();
  absl::StatusOr<TokenTable> table = TokenTable::Load(tokens_path_);
  if (!table.ok()) return table.status();
  std::lock_guard<std::mutex> lock(mutex_);
  table_ = std::make_shared<const TokenTable>(std::move(*table));
  return absl::OkStatus();
}

absl::StatusOr<Principal> Authorizer::Check(const grpc::ServerContext& call,
                                            absl::string_view rpc) const {
  if (!enabled()) return Principal{"local", Role::kOperator};
  const auto& metadata = call.client_metadata();
  auto it = metadata.find("authorization");
  if (it == metadata.end()) return CheckHeader(std::nullopt, rpc);
  return CheckHeader(absl::string_view(it->second.data(), it->second.size()), rpc);
}

absl::StatusOr<Principal> Authorizer::CheckHeader(std::optional<absl::string_view> authorization,
                                                  absl::string_view rpc) const {
  if (!enabled()) return Principal{"local", Role::kOperator};
  std::shared_ptr<const TokenTable> table;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    table = table_;
  }
  if (!authorization.has_value()) {
    return absl::UnauthenticatedError("this server needs a token: \"authorization: Bearer TOKEN\"");
  }
  const absl::string_view header = *authorization;
  constexpr absl::string_view kBearer = "Bearer ";
  if (!absl::StartsWithIgnoreCase(header, kBearer) || header.size() == kBearer.size()) {
    return absl::UnauthenticatedError("the authorization header is not \"Bearer TOKEN\"");
  }
  const Principal* principal = table->Find(header.substr(kBearer.size()));
  if (principal == nullptr) return absl::UnauthenticatedError("unknown token");
  if (!RoleMayCall(principal->role, rpc)) {
    return absl::PermissionDeniedError(absl::StrCat(
        "'", principal->subject, "' (", RoleName(principal->role), ") may not call ", rpc));
  }
  return *principal;
}

}  // namespace hyselam::service
