// The chat bridge's decisions on lines of chat.

#include "clients/xmpp/chat.h"

#include <gtest/gtest.h>

namespace hyselam::xmpp {
namespace {

TEST(ChatTest, BareJidsAndTheAllowList) {
  EXPECT_EQ(BareJid("Ana@Example.org/phone"), "ana@example.org");
  config::XmppBridgeConfig config;
  config.add_allow("ana@example.org");
  config.add_allow("@lab.example.org");
  EXPECT_TRUE(Allowed(config, "ana@example.org"));
  EXPECT_TRUE(Allowed(config, "bo@lab.example.org"));
  EXPECT_FALSE(Allowed(config, "eve@example.org"));
  EXPECT_FALSE(Allowed(config, "eve@evil-lab.example.org"));
  EXPECT_FALSE(Allowed(config::XmppBridgeConfig(), "ana@example.org")) << "empty: nobody";
}

TEST(ChatTest, CommandsKeepTheCaseOfTheirArgument) {
  EXPECT_EQ(ReadCommand("help").kind, Command::Kind::kHelp);
  EXPECT_EQ(ReadCommand("?").kind, Command::Kind::kHelp);
  Command use = ReadCommand("Use map Office-2.");
  EXPECT_EQ(use.kind, Command::Kind::kUseMap);
  EXPECT_EQ(use.argument, "Office-2");
  Command with = ReadCommand("I am with R1");
  EXPECT_EQ(with.kind, Command::Kind::kWithRobot);
  EXPECT_EQ(with.argument, "R1");
  EXPECT_EQ(ReadCommand("i'm with r2").argument, "r2");
  EXPECT_EQ(ReadCommand("Which robots are there?").kind, Command::Kind::kListRobots);
  Command about = ReadCommand("tell me about office");
  EXPECT_EQ(about.kind, Command::Kind::kSubscribe);
  EXPECT_EQ(about.argument, "office");
  EXPECT_EQ(ReadCommand("stop telling me").kind, Command::Kind::kUnsubscribe);
  // Sentences about the building are not commands.
  EXPECT_EQ(ReadCommand("On your left is the kitchen").kind, Command::Kind::kNone);
  EXPECT_EQ(ReadCommand("I am with the kitchen staff today").kind, Command::Kind::kNone);
  EXPECT_EQ(ReadCommand("where is the mug?").kind, Command::Kind::kNone);
  EXPECT_EQ(ReadCommand("tell me where the mug is").kind, Command::Kind::kNone);
}

TEST(ChatTest, NamesInAnswersToWhatIsThisPlaceCalled) {
  EXPECT_EQ(NameInAnswer("the kitchen"), "kitchen");
  EXPECT_EQ(NameInAnswer("It's the Fishbowl!"), "Fishbowl");
  EXPECT_EQ(NameInAnswer("we call it Room 3.12."), "Room 3.12");
  EXPECT_EQ(NameInAnswer("Dr. Silva's office"), "Dr. Silva's office");
  EXPECT_EQ(NameInAnswer("no idea, sorry"), "");
  EXPECT_EQ(NameInAnswer("where is the mug?"), "");
  EXPECT_EQ(NameInAnswer("On your left is the kitchen and then the lab and the gym"), "");
}

TEST(ChatTest, LongRepliesSplitAtSentenceEnds) {
  const std::string text = "One two three. Four five six! Seven eight nine? Ten.";
  const std::vector<std::string> parts = SplitReply(text, 20);
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[0], "One two three.");
  EXPECT_EQ(parts[1], "Four five six!");
  EXPECT_EQ(parts[3], "Ten.");
  // A sentence longer than the limit splits at a space, never mid-word.
  for (const std::string& part : SplitReply("alpha beta gamma delta epsilon zeta eta", 12)) {
    EXPECT_LE(part.size(), 12u);
    EXPECT_NE(part.front(), ' ');
    EXPECT_NE(part.back(), ' ');
  }
  EXPECT_EQ(SplitReply("short", 100), std::vector<std::string>{"short"});
  EXPECT_TRUE(SplitReply("", 100).empty());
}

TEST(ChatTest, TheFloodGateLetsABurstThroughThenSlowsDown) {
  FloodGate gate(5);
  int admitted = 0;
  for (int i = 0; i < 30; ++i) admitted += gate.Admit(100.0 + i * 0.001);
  EXPECT_EQ(admitted, 10);  // a burst of twice the rate
  EXPECT_FALSE(gate.Admit(100.05));
  EXPECT_TRUE(gate.Admit(100.5));  // refilled at 5 a second
}

}  // namespace
}  // namespace hyselam::xmpp
