#include "server/gr2to/render.h"

#include "server/imaging/png_codec.h"

#include <opencv2/imgproc.hpp>

namespace hyselam::gr2to {
namespace {

cv::Vec3b ColourOf(int k) {
  // Well-spread hues by the golden angle, light enough for black text.
  const double hue = std::fmod(k * 137.508, 360.0);
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2, 110, 235));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

}  // namespace

RenderInput RenderInputOf(const OccupancyGrid& grid, const Result& result, bool voronoi,
                          bool cuts) {
  RenderInput input;
  input.grid = &grid;
  input.labels = &result.labels;
  for (const Place& place : result.places) {
    RenderPlace out;
    out.index = place.index;
    out.labels = {place.index};
    out.name = std::to_string(place.index) + (place.corridor ? " corridor" : "");
    out.center = place.center;
    out.walls = place.walls;
    input.places.push_back(std::move(out));
  }
  input.doors = result.doors;
  if (voronoi) input.voronoi = &result.voronoi;
  if (cuts) input.cuts = result.cuts;
  return input;
}

cv::Mat Render(const RenderInput& input) {
  const OccupancyGrid& grid = *input.grid;
  const int rows = grid.cells.rows, cols = grid.cells.cols;
  const int scale = std::max(1, std::min(4, 1200 / std::max(rows, cols)));
  std::vector<cv::Vec3b> colour_of_label;
  for (const RenderPlace& place : input.places) {
    for (int k : place.labels) {
      if (k >= static_cast<int>(colour_of_label.size())) colour_of_label.resize(k + 1);
      colour_of_label[k] = ColourOf(place.index);
    }
  }
  cv::Mat small(rows, cols, CV_8UC3);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* cell = grid.cells.ptr<uint8_t>(r);
    const uint16_t* label = input.labels && !input.labels->empty()
                                ? input.labels->ptr<uint16_t>(r)
                                : nullptr;
    cv::Vec3b* out = small.ptr<cv::Vec3b>(r);
    for (int c = 0; c < cols; ++c) {
      const int k = label ? label[c] : 0;
      if (k > 0 && k < static_cast<int>(colour_of_label.size())) out[c] = colour_of_label[k];
      else if (cell[c] == kFree) out[c] = {255, 255, 255};
      else if (cell[c] == kOccupied) out[c] = {40, 40, 40};
      else out[c] = {170, 170, 170};
    }
  }
  cv::Mat image;
  cv::resize(small, image, cv::Size(cols * scale, rows * scale), 0, 0, cv::INTER_NEAREST);
  // Map frame to picture pixels.
  const GridFrame& frame = grid.frame;
  auto pixel = [&](Vec2 p) {
    const double dx = p.x - frame.origin_x, dy = p.y - frame.origin_y;
    const double c = std::cos(frame.origin_yaw), s = std::sin(frame.origin_yaw);
    const double col = (c * dx + s * dy) / frame.resolution;
    const double row = frame.height - (-s * dx + c * dy) / frame.resolution;
    return cv::Point(static_cast<int>(std::lround(col * scale)),
                     static_cast<int>(std::lround(row * scale)));
  };
  if (input.voronoi != nullptr) {
    for (const VoronoiEdge& edge : input.voronoi->edges) {
      cv::line(image, pixel(input.voronoi->nodes[edge.node_a].position),
               pixel(input.voronoi->nodes[edge.node_b].position), {200, 120, 0}, 1,
               cv::LINE_AA);
    }
  }
  for (const RenderPlace& place : input.places) {
    for (const WallSegment& wall : place.walls) {
      if (wall.existence >= 0.75) {
        cv::line(image, pixel(wall.start), pixel(wall.end), {0, 0, 160}, 2, cv::LINE_AA);
      } else if (wall.existence > 0.25) {
        cv::line(image, pixel(wall.start), pixel(wall.end), {200, 160, 0}, 2, cv::LINE_AA);
      } else {
        cv::line(image, pixel(wall.start), pixel(wall.end), {180, 80, 80}, 1, cv::LINE_AA);
      }
    }
  }
  for (const WallSegment& cut : input.cuts) {
    const cv::Scalar colour = cut.existence >= 1    ? cv::Scalar(255, 0, 255)
                              : cut.existence >= 0.5 ? cv::Scalar(0, 140, 255)
                                                     : cv::Scalar(255, 255, 0);
    cv::line(image, pixel(cut.start), pixel(cut.end), colour, 1, cv::LINE_AA);
  }
  for (const Door& door : input.doors) {
    cv::line(image, pixel(door.jamb_a), pixel(door.jamb_b),
             door.real ? cv::Scalar(0, 150, 0) : cv::Scalar(0, 200, 200), 2 * scale / 2 + 1);
    cv::circle(image, pixel(door.center), 2 + scale, {0, 120, 0}, cv::FILLED, cv::LINE_AA);
  }
  const double font = 0.35 + 0.1 * scale;
  for (const RenderPlace& place : input.places) {
    if (place.name.empty()) continue;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(place.name, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    cv::Point at = pixel(place.center);
    at.x -= size.width / 2;
    at.y += size.height / 2;
    cv::putText(image, place.name, at, cv::FONT_HERSHEY_SIMPLEX, font, {255, 255, 255}, 3,
                cv::LINE_AA);
    cv::putText(image, place.name, at, cv::FONT_HERSHEY_SIMPLEX, font, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  return image;
}

cv::Mat GridPicture(const OccupancyGrid& grid) {
  cv::Mat grey(grid.cells.size(), CV_8U, cv::Scalar(205));
  grey.setTo(254, grid.cells == kFree);
  grey.setTo(0, grid.cells == kOccupied);
  return grey;
}

std::string EncodePng(const cv::Mat& image) { return imaging::EncodePng(image, 1); }

}  // namespace hyselam::gr2to
