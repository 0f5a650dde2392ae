#include "server/gr2to/gridmap_io.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "server/common/status_macros.h"
#include "server/imaging/png_codec.h"

namespace hyselam::gr2to {
namespace {

constexpr absl::string_view kPngMagic = "\x89PNG\r\n\x1a\n";
constexpr absl::string_view kOctreeBinaryMagic = "# Octomap OcTree binary file";
constexpr absl::string_view kOctreeFullMagic = "# Octomap OcTree file";

absl::Status CheckCells(int64_t width, int64_t height, int64_t max_cells,
                        absl::string_view what) {
  if (width <= 0 || height <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " has no cells (", width, "x", height, ")"));
  }
  if (width > 1'000'000 || height > 1'000'000 || width * height > max_cells) {
    return absl::ResourceExhaustedError(absl::StrCat(
        what, " is ", width, "x", height, " cells, over the limit of ",
        max_cells, " cells"));
  }
  return absl::OkStatus();
}

std::string Unquote(absl::string_view value) {
  value = absl::StripAsciiWhitespace(value);
  if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') &&
      value.back() == value.front()) {
    value = value.substr(1, value.size() - 2);
  }
  return std::string(value);
}

absl::StatusOr<double> ParseNumber(absl::string_view text, absl::string_view field) {
  double value;
  // YAML allows a number in quotes: resolution: "0.05".
  if (!absl::SimpleAtod(Unquote(absl::StripAsciiWhitespace(text)), &value)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "map YAML: '", field, "' is not a number: '", text, "'"));
  }
  if (!std::isfinite(value)) {
    return absl::InvalidArgumentError(
        absl::StrCat("map YAML: '", field, "' is not finite"));
  }
  return value;
}

// Reads one whitespace-delimited PGM header token, skipping comments.
bool PgmToken(absl::string_view bytes, size_t* at, int64_t* value) {
  while (*at < bytes.size()) {
    const char c = bytes[*at];
    if (c == '#') {
      while (*at < bytes.size() && bytes[*at] != '\n') ++*at;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++*at;
    } else {
      break;
    }
  }
  int64_t number = 0;
  size_t digits = 0;
  while (*at < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[*at]))) {
    number = number * 10 + (bytes[*at] - '0');
    if (number > 1'000'000'000) return false;
    ++*at;
    ++digits;
  }
  *value = number;
  return digits > 0;
}

}  // namespace

const char* FormatName(GridmapFormat format) {
  switch (format) {
    case GridmapFormat::kRosYaml: return "ROS map YAML";
    case GridmapFormat::kPgm: return "PGM image";
    case GridmapFormat::kPng: return "PNG image";
    case GridmapFormat::kOctomapBinary: return "OctoMap binary tree (.bt)";
    case GridmapFormat::kOctomapFull: return "OctoMap full tree (.ot)";
    case GridmapFormat::kOccupancyArray: return "occupancy array";
  }
  return "unknown";
}

absl::StatusOr<RosMapYaml> ParseRosMapYaml(absl::string_view text) {
  RosMapYaml yaml;
  bool has_image = false, has_resolution = false, has_origin = false;
  absl::ConsumePrefix(&text, "\xEF\xBB\xBF");  // a UTF-8 byte order mark
  // Comments start at a '#' outside quotes; map YAMLs do not quote '#'.
  std::vector<std::string> lines;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (size_t hash = line.find('#'); hash != absl::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = absl::StripAsciiWhitespace(line);
    // Document markers and directives ("---", "...", "%YAML 1.1").
    if (line.empty() || line == "---" || line == "..." || absl::StartsWith(line, "%")) continue;
    lines.emplace_back(line);
  }
  // The origin written as a block sequence ("origin:" then "- 0.0" lines),
  // or as a flow list over several lines, as YAML writers do: one line.
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!absl::StartsWith(lines[i], "origin")) continue;
    const size_t colon = lines[i].find(':');
    if (colon == std::string::npos) continue;
    std::string value(absl::StripAsciiWhitespace(absl::string_view(lines[i]).substr(colon + 1)));
    if (value.empty()) {
      std::vector<std::string> items;
      while (i + 1 < lines.size() && absl::StartsWith(lines[i + 1], "-")) {
        items.emplace_back(absl::StripAsciiWhitespace(absl::string_view(lines[i + 1]).substr(1)));
        lines.erase(lines.begin() + static_cast<long>(i) + 1);
      }
      if (!items.empty()) lines[i] = absl::StrCat("origin: [", absl::StrJoin(items, ", "), "]");
    } else if (absl::StartsWith(value, "[") && !absl::StrContains(value, "]")) {
      while (i + 1 < lines.size() && !absl::StrContains(lines[i], "]")) {
        absl::StrAppend(&lines[i], " ", lines[i + 1]);
        lines.erase(lines.begin() + static_cast<long>(i) + 1);
      }
    }
  }
  for (absl::string_view line : lines) {
    const size_t colon = line.find(':');
    if (colon == absl::string_view::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("map YAML: cannot read the line '", line, "'"));
    }
    const std::string key(absl::StripAsciiWhitespace(line.substr(0, colon)));
    const absl::string_view value = absl::StripAsciiWhitespace(line.substr(colon + 1));
    if (key == "image") {
      yaml.image = Unquote(value);
      has_image = !yaml.image.empty();
    } else if (key == "resolution") {
      ASSIGN_OR_RETURN(yaml.resolution, ParseNumber(value, key));
      has_resolution = true;
    } else if (key == "origin") {
      absl::string_view list = value;
      if (!absl::ConsumePrefix(&list, "[") || !absl::ConsumeSuffix(&list, "]")) {
        return absl::InvalidArgumentError(
            "map YAML: 'origin' must be a list [x, y, yaw]");
      }
      std::vector<absl::string_view> parts = absl::StrSplit(list, ',');
      if (parts.size() != 2 && parts.size() != 3) {
        return absl::InvalidArgumentError(
            "map YAML: 'origin' must have 2 or 3 numbers");
      }
      ASSIGN_OR_RETURN(yaml.origin_x, ParseNumber(parts[0], "origin"));
      ASSIGN_OR_RETURN(yaml.origin_y, ParseNumber(parts[1], "origin"));
      if (parts.size() == 3) {
        ASSIGN_OR_RETURN(yaml.origin_yaw, ParseNumber(parts[2], "origin"));
      }
      has_origin = true;
    } else if (key == "negate") {
      const std::string v = absl::AsciiStrToLower(Unquote(value));
      if (v == "0" || v == "false") yaml.negate = false;
      else if (v == "1" || v == "true") yaml.negate = true;
      else return absl::InvalidArgumentError("map YAML: 'negate' must be 0 or 1");
    } else if (key == "occupied_thresh") {
      ASSIGN_OR_RETURN(yaml.occupied_thresh, ParseNumber(value, key));
    } else if (key == "free_thresh") {
      ASSIGN_OR_RETURN(yaml.free_thresh, ParseNumber(value, key));
    } else if (key == "mode") {
      yaml.mode = absl::AsciiStrToLower(Unquote(value));
    }
    // Other keys (e.g. from map_server forks) are ignored, as map_server does.
  }
  if (!has_image) return absl::InvalidArgumentError("map YAML: 'image' is missing");
  if (!has_resolution) {
    return absl::InvalidArgumentError("map YAML: 'resolution' is missing");
  }
  if (!(yaml.resolution > 0)) {
    return absl::InvalidArgumentError("map YAML: 'resolution' must be > 0");
  }
  if (!has_origin) return absl::InvalidArgumentError("map YAML: 'origin' is missing");
  if (!(yaml.free_thresh >= 0 && yaml.occupied_thresh <= 1 &&
        yaml.free_thresh < yaml.occupied_thresh)) {
    return absl::InvalidArgumentError(
        "map YAML: need 0 <= free_thresh < occupied_thresh <= 1");
  }
  if (yaml.mode != "trinary" && yaml.mode != "scale" && yaml.mode != "raw") {
    return absl::InvalidArgumentError(absl::StrCat(
        "map YAML: unknown mode '", yaml.mode, "' (trinary, scale or raw)"));
  }
  return yaml;
}

absl::StatusOr<GridmapFormat> DetectFormat(absl::string_view bytes) {
  if (absl::StartsWith(bytes, kPngMagic)) return GridmapFormat::kPng;
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2') &&
      (bytes.size() == 2 || std::isspace(static_cast<unsigned char>(bytes[2])))) {
    return GridmapFormat::kPgm;
  }
  if (absl::StartsWith(bytes, kOctreeBinaryMagic)) return GridmapFormat::kOctomapBinary;
  if (absl::StartsWith(bytes, kOctreeFullMagic)) return GridmapFormat::kOctomapFull;
  const absl::string_view head = bytes.substr(0, 4096);
  if (head.find("image:") != absl::string_view::npos &&
      head.find("resolution:") != absl::string_view::npos) {
    return GridmapFormat::kRosYaml;
  }
  if (bytes.empty()) return absl::InvalidArgumentError("the gridmap file is empty");
  return absl::InvalidArgumentError(
      "unrecognised gridmap format: expected a ROS map YAML, a PGM or PNG "
      "image, or an OctoMap .bt/.ot file");
}

absl::StatusOr<std::pair<int, int>> ImageSize(absl::string_view bytes) {
  if (absl::StartsWith(bytes, kPngMagic)) return imaging::PngSize(bytes);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    size_t at = 2;
    int64_t width = 0, height = 0, maxval = 0;
    if (!PgmToken(bytes, &at, &width) || !PgmToken(bytes, &at, &height) ||
        !PgmToken(bytes, &at, &maxval)) {
      return absl::InvalidArgumentError("the PGM header is truncated or corrupt");
    }
    if (width <= 0 || height <= 0 || width > 1'000'000 || height > 1'000'000 ||
        maxval <= 0 || maxval > 65535) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the PGM header is invalid (", width, "x", height, ", maxval ", maxval, ")"));
    }
    if (bytes[1] == '5') {
      const int64_t sample = maxval > 255 ? 2 : 1;
      if (at + 1 + width * height * sample > bytes.size()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "the PGM image is truncated: ", width, "x", height, " needs ",
            width * height * sample, " bytes of pixels"));
      }
    }
    return std::make_pair(static_cast<int>(width), static_cast<int>(height));
  }
  return absl::InvalidArgumentError("not a PNG or PGM image");
}

absl::StatusOr<cv::Mat> DecodeGreyImage(absl::string_view bytes, int64_t max_cells) {
  ASSIGN_OR_RETURN(auto size, ImageSize(bytes));
  RETURN_IF_ERROR(CheckCells(size.first, size.second, max_cells, "the image"));
  if (absl::StartsWith(bytes, kPngMagic)) return imaging::DecodePngGrey8(bytes, max_cells);
  // PGM: the header was checked by ImageSize.
  size_t at = 2;
  int64_t width = 0, height = 0, maxval = 0;
  PgmToken(bytes, &at, &width);
  PgmToken(bytes, &at, &height);
  PgmToken(bytes, &at, &maxval);
  cv::Mat grey(static_cast<int>(height), static_cast<int>(width), CV_8U);
  if (bytes[1] == '5') {
    ++at;  // the single whitespace after maxval
    const uint8_t* pixels = reinterpret_cast<const uint8_t*>(bytes.data()) + at;
    for (int r = 0; r < grey.rows; ++r) {
      uint8_t* out = grey.ptr<uint8_t>(r);
      for (int c = 0; c < grey.cols; ++c) {
        const int64_t i = int64_t{r} * width + c;
        const int v = maxval > 255 ? (pixels[2 * i] << 8) | pixels[2 * i + 1] : pixels[i];
        out[c] = static_cast<uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
      }
    }
  } else {
    for (int r = 0; r < grey.rows; ++r) {
      uint8_t* out = grey.ptr<uint8_t>(r);
      for (int c = 0; c < grey.cols; ++c) {
        int64_t v = 0;
        if (!PgmToken(bytes, &at, &v) || v > maxval) {
          return absl::InvalidArgumentError("the PGM image is truncated or corrupt");
        }
        out[c] = static_cast<uint8_t>((v * 255 + maxval / 2) / maxval);
      }
    }
  }
  return grey;
}

OccupancyGrid GridFromRosImage(const cv::Mat& grey, const RosMapYaml& yaml) {
  OccupancyGrid grid;
  grid.frame = {grey.cols, grey.rows, yaml.resolution, yaml.origin_x, yaml.origin_y,
                yaml.origin_yaw};
  // A lookup table from pixel value to state, exactly as map_server thresholds.
  uint8_t table[256];
  for (int v = 0; v < 256; ++v) {
    const double p = yaml.negate ? v / 255.0 : (255 - v) / 255.0;
    table[v] = p > yaml.occupied_thresh ? kOccupied
               : p < yaml.free_thresh   ? kFree
                                        : kUnknown;
  }
  cv::Mat lut(1, 256, CV_8U, table);
  cv::LUT(grey, lut, grid.cells);
  return grid;
}

OccupancyGrid GridFromBareImage(const cv::Mat& grey, double resolution,
                                double origin_x, double origin_y,
                                double origin_yaw) {
  OccupancyGrid grid;
  grid.frame = {grey.cols, grey.rows, resolution, origin_x, origin_y, origin_yaw};
  uint8_t table[256];
  for (int v = 0; v < 256; ++v) {
    table[v] = v >= 250 ? kFree : v < 128 ? kOccupied : kUnknown;
  }
  cv::Mat lut(1, 256, CV_8U, table);
  cv::LUT(grey, lut, grid.cells);
  return grid;
}

absl::StatusOr<OccupancyGrid> GridFromOccupancyArray(
    absl::string_view data, int width, int height, double resolution,
    double origin_x, double origin_y, double origin_yaw, int64_t max_cells) {
  RETURN_IF_ERROR(CheckCells(width, height, max_cells, "the occupancy array"));
  if (static_cast<int64_t>(data.size()) != int64_t{width} * height) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the occupancy array has ", data.size(), " bytes, expected ",
        int64_t{width} * height, " for ", width, "x", height));
  }
  OccupancyGrid grid;
  grid.frame = {width, height, resolution, origin_x, origin_y, origin_yaw};
  grid.cells.create(height, width, CV_8U);
  for (int r = 0; r < height; ++r) {
    // ROS rows start at the bottom; ours at the top.
    const int8_t* source =
        reinterpret_cast<const int8_t*>(data.data()) + int64_t{height - 1 - r} * width;
    uint8_t* out = grid.cells.ptr<uint8_t>(r);
    for (int c = 0; c < width; ++c) {
      const int v = source[c];
      out[c] = v < 0 || v > 100 ? kUnknown : v >= 65 ? kOccupied : v <= 19 ? kFree : kUnknown;
    }
  }
  return grid;
}

absl::StatusOr<OctreeHeader> CheckOctree(absl::string_view bytes) {
  OctreeHeader header;
  header.binary = absl::StartsWith(bytes, kOctreeBinaryMagic);
  if (!header.binary && !absl::StartsWith(bytes, kOctreeFullMagic)) {
    return absl::InvalidArgumentError("not an OctoMap file (bad first line)");
  }
  size_t at = 0;
  bool has_res = false, has_data = false;
  for (int line_number = 0; line_number < 256 && at < bytes.size(); ++line_number) {
    const size_t end = bytes.find('\n', at);
    if (end == absl::string_view::npos) break;
    absl::string_view line = absl::StripAsciiWhitespace(bytes.substr(at, end - at));
    at = end + 1;
    if (line.empty() || line[0] == '#') continue;
    std::vector<absl::string_view> parts =
        absl::StrSplit(line, ' ', absl::SkipWhitespace());
    if (parts[0] == "data") {
      has_data = true;
      break;
    }
    if (parts.size() < 2) continue;
    if (parts[0] == "id") {
      header.id = std::string(parts[1]);
    } else if (parts[0] == "size") {
      if (!absl::SimpleAtoi(parts[1], &header.size) || header.size < 0) {
        return absl::InvalidArgumentError("OctoMap header: bad 'size'");
      }
    } else if (parts[0] == "res") {
      if (!absl::SimpleAtod(parts[1], &header.resolution) ||
          !std::isfinite(header.resolution) || header.resolution < 1e-4 ||
          header.resolution > 100) {
        return absl::InvalidArgumentError(
            "OctoMap header: 'res' must be a number between 0.0001 and 100");
      }
      has_res = true;
    }
  }
  if (!has_data) {
    return absl::InvalidArgumentError("OctoMap header: no 'data' line (truncated?)");
  }
  if (!has_res) return absl::InvalidArgumentError("OctoMap header: 'res' is missing");
  if (header.id.empty() && header.binary) header.id = "OcTree";
  if (header.id != "OcTree") {
    return absl::InvalidArgumentError(absl::StrCat(
        "OctoMap tree type '", header.id, "' is not supported (only OcTree)"));
  }
  header.data_offset = at;
  // Walk the node stream the way OctoMap's readers will, with their depth
  // limit (16) that they do not check themselves.
  const absl::string_view data = bytes.substr(at);
  size_t pos = 0;
  int64_t nodes = 0;
  if (header.size > 0) {
    std::vector<int> stack{0};  // depths of nodes still to read
    while (!stack.empty()) {
      const int depth = stack.back();
      stack.pop_back();
      ++nodes;
      if (header.binary) {
        if (pos + 2 > data.size()) {
          return absl::InvalidArgumentError("the OctoMap data is truncated");
        }
        const uint8_t codes[2] = {uint8_t(data[pos]), uint8_t(data[pos + 1])};
        pos += 2;
        // Children with their own children are read after this node, in
        // order; push them reversed so the first is read first.
        for (int i = 7; i >= 0; --i) {
          const int bits = (codes[i / 4] >> ((i % 4) * 2)) & 3;
          if (bits == 3) {
            if (depth + 1 >= 16) {
              return absl::InvalidArgumentError("the OctoMap tree is deeper than 16");
            }
            stack.push_back(depth + 1);
          } else if (bits != 0) {
            ++nodes;
          }
        }
      } else {
        if (pos + 5 > data.size()) {
          return absl::InvalidArgumentError("the OctoMap data is truncated");
        }
        float value;
        std::memcpy(&value, data.data() + pos, sizeof(value));
        if (!std::isfinite(value)) {
          return absl::InvalidArgumentError("the OctoMap data holds a non-finite value");
        }
        const uint8_t children = uint8_t(data[pos + 4]);
        pos += 5;
        for (int i = 7; i >= 0; --i) {
          if (children & (1 << i)) {
            if (depth + 1 > 16) {
              return absl::InvalidArgumentError("the OctoMap tree is deeper than 16");
            }
            stack.push_back(depth + 1);
          }
        }
      }
      if (nodes > 200'000'000) {
        return absl::ResourceExhaustedError("the OctoMap has too many nodes");
      }
    }
  }
  return header;
}

absl::StatusOr<std::unique_ptr<octomap::OcTree>> ReadOctree(absl::string_view bytes) {
  ASSIGN_OR_RETURN(OctreeHeader header, CheckOctree(bytes));
  std::istringstream stream(std::string(bytes), std::ios::in | std::ios::binary);
  if (header.binary) {
    auto tree = std::make_unique<octomap::OcTree>(header.resolution);
    if (!tree->readBinary(stream)) {
      return absl::InvalidArgumentError("OctoMap could not read the binary tree");
    }
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(stream));
  auto* tree = dynamic_cast<octomap::OcTree*>(abstract.get());
  if (tree == nullptr) {
    return absl::InvalidArgumentError("OctoMap could not read the tree");
  }
  abstract.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

std::string EncodePgm(const OccupancyGrid& grid) {
  std::string out = absl::StrCat("P5\n", grid.cells.cols, " ", grid.cells.rows, "\n255\n");
  const size_t header = out.size();
  out.resize(header + static_cast<size_t>(grid.cells.cols) * grid.cells.rows);
  for (int r = 0; r < grid.cells.rows; ++r) {
    const uint8_t* row = grid.cells.ptr<uint8_t>(r);
    for (int c = 0; c < grid.cells.cols; ++c) {
      out[header + static_cast<size_t>(r) * grid.cells.cols + c] =
          static_cast<char>(row[c] == kFree ? 254 : row[c] == kOccupied ? 0 : 205);
    }
  }
  return out;
}

std::string EncodeRosYaml(const OccupancyGrid& grid, absl::string_view image_name) {
  return absl::StrFormat(
      "image: %s\nresolution: %.6g\norigin: [%.6f, %.6f, %.6f]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
      std::string(image_name), grid.frame.resolution, grid.frame.origin_x,
      grid.frame.origin_y, grid.frame.origin_yaw);
}

}  // namespace hyselam::gr2to
