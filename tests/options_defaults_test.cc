// The defaults documented in proto/hyselam/config/options.proto ("(default
// 1.5 m2)") are the ones the code fills in: read the .proto's comments,
// apply each WithDefaults to an empty message, compare field by field.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "hyselam/config/options.pb.h"
#include "server/core/options.h"
#include "server/gr2to/options.h"
#include "server/localization/options.h"
#include "server/merge/topo_merge.h"

namespace hyselam {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

struct Documented {
  std::string field;
  std::string text;  // what follows "default " up to ")" or ","
};

// message name -> the fields whose comment states a default. A comment
// block goes with the fields right after it; a "(default X)" belongs to
// the last of them named before it in the comment ("min_place_area
// (default 1.0 m2)"), else to the first.
std::map<std::string, std::vector<Documented>> ReadDocumentedDefaults() {
  std::ifstream in(HYSELAM_SOURCE_DIR "/proto/hyselam/config/options.proto");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::map<std::string, std::vector<Documented>> out;
  const std::regex message_line(R"(^message (\w+) \{)");
  const std::regex field_line(R"(^\s+(?:(?:repeated|optional)\s+)?[\w.]+\s+(\w+)\s*=\s*\d+;)");
  const std::regex default_text(R"(\(default ([^,);]+))");
  // Every field of every message, to know a field's name in a comment.
  std::map<std::string, std::vector<std::string>> all_fields;
  {
    std::string current;
    std::smatch f;
    for (const std::string& line : lines) {
      if (std::regex_search(line, f, message_line)) current = f[1];
      else if (std::regex_search(line, f, field_line)) all_fields[current].push_back(f[1]);
    }
  }
  std::string message, comment;
  std::smatch m;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (std::regex_search(line, m, message_line)) {
      message = m[1];
      comment.clear();
      continue;
    }
    if (line.find("//") != std::string::npos) {
      comment += line.substr(line.find("//") + 2) + " ";
      continue;
    }
    if (!std::regex_search(line, m, field_line)) {
      comment.clear();
      continue;
    }
    std::vector<std::string> fields;
    for (size_t k = i; k < lines.size() && std::regex_search(lines[k], m, field_line); ++k) {
      fields.push_back(m[1]);
      i = k;
    }
    size_t unnamed = 0;
    for (auto it = std::sregex_iterator(comment.begin(), comment.end(), default_text);
         it != std::sregex_iterator(); ++it) {
      const size_t at = static_cast<size_t>(it->position(0));
      // A field named just before it owns it ("min_place_area (default
      // 1.0 m2)"); else the next of the fields after the comment.
      // The word right before "(default": a field's name, or not.
      std::string before = comment.substr(0, at);
      while (!before.empty() && before.back() == ' ') before.pop_back();
      const size_t word = before.find_last_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_");
      const std::string last_word = before.substr(word == std::string::npos ? 0 : word + 1);
      std::string owner;
      for (const std::string& f : all_fields[message]) {
        if (f == last_word) owner = f;
      }
      if (owner.empty()) owner = fields[std::min(unnamed++, fields.size() - 1)];
      out[message].push_back({owner, (*it)[1]});
    }
    comment.clear();
  }
  return out;
}

// "1.5 m2" -> 1.5, "256 MiB" -> 268435456, "16 million" -> 16e6; false when
// the text does not start with a number.
bool Number(const std::string& text, double* value) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(R"(^\s*(-?[0-9.]+)\s*(\w*))"))) return false;
  *value = std::stod(m[1]);
  const std::string unit = m[2];
  if (unit == "KiB") *value *= 1024;
  if (unit == "MiB") *value *= 1024 * 1024;
  if (unit == "GiB") *value *= 1024.0 * 1024 * 1024;
  if (unit == "million") *value *= 1e6;
  return true;
}

void Check(const Message& filled, const std::vector<Documented>& documented) {
  const auto* descriptor = filled.GetDescriptor();
  const auto* reflection = filled.GetReflection();
  int checked = 0;
  for (const Documented& d : documented) {
    const FieldDescriptor* field = descriptor->FindFieldByName(d.field);
    ASSERT_NE(field, nullptr) << descriptor->name() << "." << d.field;
    if (field->is_repeated()) continue;
    double want = 0, got = 0;
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE: got = reflection->GetDouble(filled, field); break;
      case FieldDescriptor::CPPTYPE_FLOAT: got = reflection->GetFloat(filled, field); break;
      case FieldDescriptor::CPPTYPE_INT32: got = reflection->GetInt32(filled, field); break;
      case FieldDescriptor::CPPTYPE_INT64: got = reflection->GetInt64(filled, field); break;
      case FieldDescriptor::CPPTYPE_UINT32: got = reflection->GetUInt32(filled, field); break;
      case FieldDescriptor::CPPTYPE_STRING: {
        std::string text = d.text;
        while (!text.empty() && text.back() == ' ') text.pop_back();
        if (text == "none" || text.find(' ') != std::string::npos) continue;  // prose
        EXPECT_EQ(reflection->GetString(filled, field), text)
            << descriptor->name() << "." << d.field << ": documented \"" << d.text << "\"";
        ++checked;
        continue;
      }
      default: continue;
    }
    if (!Number(d.text, &want)) continue;  // "the number of cores", "none"
    EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, std::abs(want)))
        << descriptor->name() << "." << d.field << ": documented \"" << d.text << "\", set "
        << got;
    ++checked;
  }
  EXPECT_GT(checked, 0) << descriptor->name();
}

TEST(OptionsDefaultsTest, TheDocumentedDefaultsAreTheCodes) {
  const auto documented = ReadDocumentedDefaults();
  ASSERT_FALSE(documented.empty());
  Check(gr2to::WithDefaults(config::Gr2ToOptions()), documented.at("Gr2ToOptions"));
  Check(merge::WithDefaults(config::MergeOptions()), documented.at("MergeOptions"));
  Check(localization::WithDefaults(config::LocalizationOptions()),
        documented.at("LocalizationOptions"));
  const config::ServerConfig server = core::WithDefaults(config::ServerConfig());
  Check(server.limits(), documented.at("Limits"));
  Check(server, documented.at("ServerConfig"));
}

}  // namespace
}  // namespace hyselam

namespace hyselam {
namespace {

TEST(Gr2ToOptionsTest, DefaultsPassAndValuesTheEngineCannotUseAreRefusedByName) {
  EXPECT_TRUE(gr2to::ValidateOptions(gr2to::WithDefaults(config::Gr2ToOptions())).ok());
  // Found by the config fuzzer: the engine turned this area into a cell
  // count that does not fit an int64.
  absl::StatusOr<config::ServerConfig> huge = core::ParseServerConfig(
      "gr2to { min_place_area: 1e42 }");
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(huge.status().message().find("gr2to.min_place_area"), std::string::npos)
      << huge.status();
  for (const char* bad : {"gr2to { door_min: -1 }", "gr2to { door_min: 2 door_max: 1 }",
                          "gr2to { p_max: 0.9 p_min: 0.2 }", "gr2to { zmin: 2 zmax: 1 }",
                          "gr2to { door_depth: inf }", "gr2to { max_cells: -5 }"}) {
    EXPECT_FALSE(core::ParseServerConfig(bad).ok()) << bad;
  }
  EXPECT_TRUE(core::ParseServerConfig("gr2to { door_min: 0.7 door_max: 1.2 }").ok());
}

}  // namespace
}  // namespace hyselam
