// Reading gridmaps: the formats' rules, and what bad files get.

#include "server/gr2to/gridmap_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "server/gr2to/decode.h"
#include "server/gr2to/fuzz_map_decoders.h"
#include "server/gr2to/options.h"
#include "server/imaging/png_codec.h"
#include "tests/testing/synthetic_floor.h"

namespace hyselam::gr2to {
namespace {

using ::testing::HasSubstr;

config::Gr2ToOptions Defaults() { return WithDefaults(config::Gr2ToOptions()); }

std::string Pgm(int width, int height, const std::vector<uint8_t>& pixels) {
  return "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n" +
         std::string(pixels.begin(), pixels.end());
}

absl::Status DecodeStatus(const std::string& yaml, const std::string& data,
                          double resolution = 0, double origin_x = 0) {
  GridmapSource source;
  source.yaml = yaml;
  source.data = data;
  source.resolution = resolution;
  source.origin_x = origin_x;
  return DecodeGridmap(source, Defaults()).status();
}

TEST(RosMapYamlTest, ReadsEveryFieldWithCommentsAndQuotes) {
  auto yaml = ParseRosMapYaml(
      "# a map\nimage: \"floor 1.pgm\"\nresolution: 0.025  # metres\n"
      "origin: [-10.5, 4.25, 0.1]\nnegate: 1\noccupied_thresh: 0.7\nfree_thresh: 0.2\n"
      "mode: scale\nextra: ignored\n");
  ASSERT_TRUE(yaml.ok()) << yaml.status();
  EXPECT_EQ(yaml->image, "floor 1.pgm");
  EXPECT_DOUBLE_EQ(yaml->resolution, 0.025);
  EXPECT_DOUBLE_EQ(yaml->origin_x, -10.5);
  EXPECT_DOUBLE_EQ(yaml->origin_y, 4.25);
  EXPECT_DOUBLE_EQ(yaml->origin_yaw, 0.1);
  EXPECT_TRUE(yaml->negate);
  EXPECT_EQ(yaml->mode, "scale");
}

// What YAML writers such as PyYAML's dump produce: a byte order mark,
// directives and document markers, the origin as a block sequence or over
// several lines, numbers in quotes.
TEST(RosMapYamlTest, ReadsTheFormsYamlWritersProduce) {
  auto block = ParseRosMapYaml(
      "\xEF\xBB\xBF%YAML 1.1\n---\nimage: floor.pgm\nresolution: '0.05'\norigin:\n- -2.5\n"
      "- 1.0\n- 0.0\nnegate: 0\n...\n");
  ASSERT_TRUE(block.ok()) << block.status();
  EXPECT_DOUBLE_EQ(block->resolution, 0.05);
  EXPECT_DOUBLE_EQ(block->origin_x, -2.5);
  EXPECT_DOUBLE_EQ(block->origin_y, 1.0);
  auto flow = ParseRosMapYaml("image: floor.pgm\nresolution: 0.05\norigin: [3.0,\n  4.0, 0.5]\n");
  ASSERT_TRUE(flow.ok()) << flow.status();
  EXPECT_DOUBLE_EQ(flow->origin_y, 4.0);
  EXPECT_DOUBLE_EQ(flow->origin_yaw, 0.5);
}

TEST(RosMapYamlTest, MissingOrBadFieldsAreNamed) {
  const std::pair<std::string, std::string> cases[] = {
      {"resolution: 0.05\norigin: [0, 0, 0]\n", "'image' is missing"},
      {"image: a.pgm\norigin: [0, 0, 0]\n", "'resolution' is missing"},
      {"image: a.pgm\nresolution: 0.05\n", "'origin' is missing"},
      {"image: a.pgm\nresolution: 0\norigin: [0, 0, 0]\n", "must be > 0"},
      {"image: a.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "must be > 0"},
      {"image: a.pgm\nresolution: 0.05\norigin: [nan, 0, 0]\n", "not finite"},
      {"image: a.pgm\nresolution: 0.05\norigin: [0, inf, 0]\n", "not finite"},
      {"image: a.pgm\nresolution: 0.05\norigin: 3\n", "list"},
      {"image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n", "mode"},
      {"image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.9\n", "free_thresh"},
      {"image: a.pgm\nresolution: abc\norigin: [0, 0, 0]\n", "not a number"},
  };
  for (const auto& [text, message] : cases) {
    auto yaml = ParseRosMapYaml(text);
    ASSERT_FALSE(yaml.ok()) << text;
    EXPECT_EQ(yaml.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(yaml.status().message()), HasSubstr(message)) << text;
  }
}

TEST(RosImageTest, ThresholdsAndNegateAsMapServerReadsThem) {
  const cv::Mat grey = (cv::Mat_<uint8_t>(1, 5) << 0, 80, 128, 200, 255);
  RosMapYaml yaml;
  yaml.resolution = 0.05;
  // p = (255 - v) / 255: 1.0, 0.69, 0.50, 0.22, 0.0
  OccupancyGrid grid = GridFromRosImage(grey, yaml);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 0), kOccupied);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 1), kOccupied);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 2), kUnknown);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 3), kUnknown);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 4), kFree);
  yaml.negate = true;  // p = v / 255
  grid = GridFromRosImage(grey, yaml);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 0), kFree);
  EXPECT_EQ(grid.cells.at<uint8_t>(0, 4), kOccupied);
}

TEST(OccupancyArrayTest, RowZeroIsTheBottomAndMinusOneIsUnknown) {
  // 2x2: bottom row (first in the data) free, occupied; top row unknown, 50.
  const std::string data = {0, 100, -1, 50};
  auto grid = GridFromOccupancyArray(data, 2, 2, 0.1, 1, 2, 0, 100);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->cells.at<uint8_t>(1, 0), kFree);      // image row 1 = bottom
  EXPECT_EQ(grid->cells.at<uint8_t>(1, 1), kOccupied);
  EXPECT_EQ(grid->cells.at<uint8_t>(0, 0), kUnknown);
  EXPECT_EQ(grid->cells.at<uint8_t>(0, 1), kUnknown);
  EXPECT_EQ(GridFromOccupancyArray(data, 3, 2, 0.1, 0, 0, 0, 100).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(GridFromOccupancyArray(data, 2, 2, 0.1, 0, 0, 0, 3).status().code(),
            absl::StatusCode::kResourceExhausted);
}

TEST(DetectFormatTest, FromTheContent) {
  EXPECT_EQ(*DetectFormat(Pgm(1, 1, {254})), GridmapFormat::kPgm);
  EXPECT_EQ(*DetectFormat(imaging::EncodePng(cv::Mat(2, 2, CV_8U, cv::Scalar(1)))),
            GridmapFormat::kPng);
  EXPECT_EQ(*DetectFormat("# Octomap OcTree binary file\n"), GridmapFormat::kOctomapBinary);
  EXPECT_EQ(*DetectFormat("# Octomap OcTree file\n"), GridmapFormat::kOctomapFull);
  EXPECT_EQ(*DetectFormat("image: a.pgm\nresolution: 0.05\n"), GridmapFormat::kRosYaml);
  EXPECT_EQ(DetectFormat("GIF89a...").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(DetectFormat("").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ImageDecodeTest, PngPgmAsciiPgmAndSixteenBitPgm) {
  const cv::Mat image = (cv::Mat_<uint8_t>(2, 3) << 0, 128, 255, 10, 20, 30);
  auto png = DecodeGreyImage(imaging::EncodePng(image), 100);
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ(cv::countNonZero(*png != image), 0);
  auto pgm = DecodeGreyImage(Pgm(3, 2, {0, 128, 255, 10, 20, 30}), 100);
  ASSERT_TRUE(pgm.ok());
  EXPECT_EQ(cv::countNonZero(*pgm != image), 0);
  auto ascii = DecodeGreyImage("P2\n# comment\n3 1\n15\n0 15 5\n", 100);
  ASSERT_TRUE(ascii.ok()) << ascii.status();
  EXPECT_EQ(ascii->at<uint8_t>(0, 1), 255);
  EXPECT_EQ(ascii->at<uint8_t>(0, 2), 85);
  auto wide = DecodeGreyImage(std::string("P5\n1 1\n65535\n\xff\xff", 16), 100);
  ASSERT_TRUE(wide.ok()) << wide.status();
  EXPECT_EQ(wide->at<uint8_t>(0, 0), 255);
}

TEST(ImageDecodeTest, CorruptTruncatedAndOversizedImagesAreRefused) {
  const std::string png = imaging::EncodePng(cv::Mat(50, 50, CV_8U, cv::Scalar(254)));
  EXPECT_EQ(DecodeGreyImage(png.substr(0, png.size() / 2), 10000).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::string broken = png;
  for (size_t i = 40; i < broken.size(); i += 7) broken[i] ^= 0x5a;
  EXPECT_FALSE(DecodeGreyImage(broken, 10000).ok());
  EXPECT_EQ(DecodeGreyImage(Pgm(4, 4, {1, 2, 3}), 100).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeGreyImage("P5\n0 4\n255\n", 100).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto big = DecodeGreyImage(png, 100);
  EXPECT_EQ(big.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(big.status().message()), HasSubstr("over the limit"));
}

TEST(DecodeGridmapTest, BadUploadsNameTheProblem) {
  const std::string pgm = Pgm(3, 3, std::vector<uint8_t>(9, 254));
  EXPECT_THAT(std::string(DecodeStatus("image: a.pgm\nresolution: 0.05\norigin: [0,0,0]\n", "")
                              .message()),
              HasSubstr("no image was sent"));
  EXPECT_THAT(std::string(DecodeStatus("", pgm, -0.5).message()), HasSubstr("resolution"));
  EXPECT_THAT(std::string(DecodeStatus("", pgm, 0.05, NAN).message()), HasSubstr("origin"));
  EXPECT_THAT(std::string(DecodeStatus("", Pgm(3, 3, std::vector<uint8_t>(9, 0))).message()),
              HasSubstr("no free space"));
  EXPECT_THAT(std::string(DecodeStatus("", "image: a.pgm\nresolution: 0.05\n").message()),
              HasSubstr("YAML"));
  EXPECT_TRUE(DecodeStatus("", pgm).ok()) << "a bare image defaults to 0.05 m";
}

TEST(OctreeCheckTest, TruncatedDeepOrForeignTreesAreRefusedBeforeOctomapReadsThem) {
  testing::FloorSpec spec;
  spec.resolution = 0.2;
  spec.rooms_above = 1;
  spec.rooms_below = 1;
  const testing::SyntheticFloor floor = testing::MakeOfficeFloor(spec);
  for (bool binary : {true, false}) {
    const std::string tree = floor.Octree(binary);
    ASSERT_TRUE(CheckOctree(tree).ok()) << CheckOctree(tree).status();
    EXPECT_THAT(std::string(CheckOctree(tree.substr(0, tree.size() - 10)).status().message()),
                HasSubstr("truncated"));
    std::string colour = tree;
    colour.replace(colour.find("id OcTree"), 9, "id ColorOcTree");
    EXPECT_THAT(std::string(CheckOctree(colour).status().message()), HasSubstr("not supported"));
    std::string resolution = tree;
    const size_t at = resolution.find("res ");
    resolution.replace(at, resolution.find('\n', at) - at, "res -1");
    EXPECT_EQ(CheckOctree(resolution).status().code(), absl::StatusCode::kInvalidArgument);
  }
  // A binary tree that claims children below depth 16.
  std::string deep = "# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.1\ndata\n";
  deep.append(40, '\xc0');  // every node: child 3 has children
  EXPECT_THAT(std::string(CheckOctree(deep).status().message()), HasSubstr("deeper than 16"));
  EXPECT_THAT(std::string(CheckOctree("# Octomap OcTree file\nid OcTree\nres 0.1\n")
                              .status()
                              .message()),
              HasSubstr("data"));
}

// Random and mutated files of every format through every decoder: none may
// crash. (`make fuzz` builds the same entry point for libFuzzer.)
TEST(MapDecodersFuzzTest, MutatedFilesNeverCrash) {
  testing::FloorSpec spec;
  spec.resolution = 0.25;
  spec.rooms_above = 1;
  spec.rooms_below = 1;
  const testing::SyntheticFloor floor = testing::MakeOfficeFloor(spec);
  const std::vector<std::string> seeds = {
      floor.Pgm(), imaging::EncodePng(floor.pixels), floor.Octree(true), floor.Octree(false),
      floor.Yaml("a.pgm"), "P2\n2 2\n255\n0 1 2 3\n"};
  std::mt19937 random(12345);
  for (int round = 0; round < 1500; ++round) {
    std::string bytes = seeds[round % seeds.size()];
    const int mutations = 1 + static_cast<int>(random() % 8);
    for (int m = 0; m < mutations && !bytes.empty(); ++m) {
      const size_t at = random() % bytes.size();
      switch (random() % 4) {
        case 0: bytes[at] = static_cast<char>(random()); break;
        case 1: bytes.resize(at); break;
        case 2: bytes.insert(at, 1 + random() % 16, static_cast<char>(random())); break;
        case 3: bytes.erase(at, 1 + random() % 16); break;
      }
    }
    FuzzMapDecoders(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(random());
  FuzzMapDecoders(reinterpret_cast<const uint8_t*>(noise.data()), noise.size());
}

}  // namespace
}  // namespace hyselam::gr2to
