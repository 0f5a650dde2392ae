// Tokens files and the role table.

#include "server/service/auth.h"

#include <gtest/gtest.h>

namespace hyselam::service {
namespace {

std::string Line(const std::string& token, const std::string& subject, const std::string& role) {
  return "sha256:" + Sha256Hex(token) + " " + subject + " " + role + "\n";
}

TEST(Sha256Test, KnownDigest) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(NewTokenTest, TokensAreLongAndDifferent) {
  auto a = NewToken(), b = NewToken();
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->size(), 43u);
  EXPECT_NE(*a, *b);
}

TEST(TokenTableTest, FindsTokensByTheirHashOnly) {
  auto table = TokenTable::Parse("# robots\n\n" + Line("secret-1", "r1", "robot") +
                                     "  " + Line("secret-2", "ops", "operator"),
                                 "tokens");
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->size(), 2u);
  const Principal* r1 = table->Find("secret-1");
  ASSERT_NE(r1, nullptr);
  EXPECT_EQ(r1->subject, "r1");
  EXPECT_EQ(r1->role, Role::kRobot);
  EXPECT_EQ(table->Find("secret-3"), nullptr);
  EXPECT_EQ(table->Find(Sha256Hex("secret-1")), nullptr) << "the hash is not the token";
}

TEST(TokenTableTest, BadLinesAreRefusedWithTheirNumber) {
  const std::string good = Line("a", "r1", "robot");
  struct Bad {
    std::string text;
    std::string says;
  };
  for (const Bad& bad : std::vector<Bad>{
           {good + Line("a", "r2", "robot"), "tokens:2: the same token is listed twice"},
           {good + Line("b", "r1", "chat"), "tokens:2: subject 'r1' has a token already"},
           {"# x\n" + Line("b", "r2", "pilot"), "tokens:2: unknown role 'pilot'"},
           {"plaintext-token r1 robot\n", "tokens:1: the token must be stored hashed"},
           {"sha256:abcd r1 robot\n", "tokens:1: a SHA-256 hash has 64 hex digits"},
           {good + good.substr(0, 20) + "\n", "tokens:2: expected"},
       }) {
    auto table = TokenTable::Parse(bad.text, "tokens");
    ASSERT_FALSE(table.ok()) << bad.text;
    EXPECT_EQ(table.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(table.status().message().find(bad.says), std::string::npos) << table.status();
  }
}

TEST(RoleTableTest, EachRoleCallsWhatItNeeds) {
  for (Role role : {Role::kRobot, Role::kChat, Role::kPlanner, Role::kOperator}) {
    EXPECT_TRUE(RoleMayCall(role, "ListMaps")) << RoleName(role);
    EXPECT_TRUE(RoleMayCall(role, "Route")) << RoleName(role);
    EXPECT_TRUE(RoleMayCall(role, "LocateObject")) << RoleName(role);
  }
  EXPECT_TRUE(RoleMayCall(Role::kRobot, "ReportPose"));
  EXPECT_TRUE(RoleMayCall(Role::kRobot, "StreamPoses"));
  EXPECT_TRUE(RoleMayCall(Role::kRobot, "AddSignature"));
  EXPECT_TRUE(RoleMayCall(Role::kRobot, "Classify"));
  EXPECT_FALSE(RoleMayCall(Role::kRobot, "Converse"));
  EXPECT_FALSE(RoleMayCall(Role::kRobot, "DeleteMap"));
  EXPECT_TRUE(RoleMayCall(Role::kChat, "Converse"));
  EXPECT_FALSE(RoleMayCall(Role::kChat, "ReportPose"));
  EXPECT_FALSE(RoleMayCall(Role::kChat, "UndoMerge"));
  EXPECT_TRUE(RoleMayCall(Role::kPlanner, "Watch"));
  EXPECT_FALSE(RoleMayCall(Role::kPlanner, "Converse"));
  EXPECT_FALSE(RoleMayCall(Role::kPlanner, "RenamePlace"));
  for (const char* rpc : {"DeleteMap", "UndoMerge", "UploadGridmap", "Train", "SomethingNew"}) {
    EXPECT_TRUE(RoleMayCall(Role::kOperator, rpc)) << rpc;
    EXPECT_FALSE(RoleMayCall(Role::kPlanner, rpc)) << rpc;
  }
}

}  // namespace
}  // namespace hyselam::service
