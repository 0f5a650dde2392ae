#include "server/map/map_snapshot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/common/text.h"
#include "server/imaging/png_codec.h"

namespace hyselam::map {

Vec2 ToVec2(const v1::Point2& p) { return {p.x(), p.y()}; }
Vec2 ToVec2(const v1::Point3& p) { return {p.x(), p.y()}; }

v1::Point2 ToPoint2(Vec2 p) {
  v1::Point2 out;
  out.set_x(p.x);
  out.set_y(p.y);
  return out;
}

std::vector<Vec2> ToVecs(const v1::Polygon& polygon) {
  std::vector<Vec2> points;
  points.reserve(polygon.points_size());
  for (const v1::Point2& p : polygon.points()) points.push_back(ToVec2(p));
  return points;
}

v1::Polygon ToPolygon(const std::vector<Vec2>& points) {
  v1::Polygon polygon;
  for (Vec2 p : points) *polygon.add_points() = ToPoint2(p);
  return polygon;
}

int TopologyData::VertexAt(Vec2 p) const {
  const GridCell cell = frame.CellAt(p);
  if (!frame.Contains(cell)) return 0;
  return labels[static_cast<size_t>(cell.row) * frame.width + cell.col];
}

int TopologyData::VertexNear(Vec2 p, double radius) const {
  const GridCell cell = frame.CellAt(p);
  const int reach = static_cast<int>(std::ceil(radius / frame.resolution));
  if (cell.col < -reach || cell.row < -reach || cell.col >= frame.width + reach ||
      cell.row >= frame.height + reach) {
    return 0;
  }
  if (frame.Contains(cell)) {
    const int k = labels[static_cast<size_t>(cell.row) * frame.width + cell.col];
    if (k > 0) return k;
  }
  int best = 0;
  int best_distance = reach * reach + 1;
  for (int dr = -reach; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      const int distance = dr * dr + dc * dc;
      if (distance >= best_distance) continue;
      const GridCell near{cell.col + dc, cell.row + dr};
      if (!frame.Contains(near)) continue;
      const int k = labels[static_cast<size_t>(near.row) * frame.width + near.col];
      if (k > 0) {
        best = k;
        best_distance = distance;
      }
    }
  }
  return best;
}

absl::StatusOr<std::shared_ptr<const TopologyData>> DecodeTopology(
    v1::Topology topology) {
  auto data = std::make_shared<TopologyData>();
  data->frame.width = topology.width();
  data->frame.height = topology.height();
  data->frame.resolution = topology.resolution();
  data->frame.origin_x = topology.origin().x();
  data->frame.origin_y = topology.origin().y();
  data->frame.origin_yaw = topology.origin().yaw();
  const std::string& png = topology.labels_png();
  if (!png.empty()) {
    absl::StatusOr<cv::Mat> decoded = imaging::DecodePngGrey16(
        png, int64_t{topology.width()} * topology.height());
    if (!decoded.ok() || decoded->cols != topology.width() ||
        decoded->rows != topology.height()) {
      return absl::InvalidArgumentError(
          "the topology's label image is corrupt or does not match its size");
    }
    const cv::Mat& labels = *decoded;
    data->labels.resize(static_cast<size_t>(labels.rows) * labels.cols);
    for (int r = 0; r < labels.rows; ++r) {
      const uint16_t* row = labels.ptr<uint16_t>(r);
      std::copy(row, row + labels.cols, data->labels.begin() + r * labels.cols);
    }
  } else {
    data->labels.assign(static_cast<size_t>(topology.width()) * topology.height(), 0);
  }
  topology.clear_labels_png();
  data->topology = std::move(topology);
  return std::shared_ptr<const TopologyData>(std::move(data));
}

MapSnapshot::MapSnapshot(v1::MapInfo info, std::vector<v1::Place> places,
                         std::vector<v1::Connection> connections,
                         std::vector<v1::ObjectInstance> objects,
                         std::shared_ptr<const TopologyData> topology)
    : info_(std::move(info)), topology_(std::move(topology)) {
  for (v1::Place& place : places) places_.emplace(place.id(), std::move(place));
  for (v1::Connection& c : connections) connections_.emplace(c.id(), std::move(c));
  for (v1::ObjectInstance& o : objects) objects_.emplace(o.id(), std::move(o));
  BuildIndexes();
}

std::shared_ptr<const MapSnapshot> MapSnapshot::Apply(
    const v1::MapDelta& delta, std::shared_ptr<const TopologyData> topology,
    const v1::GridmapInfo* gridmap) const {
  auto next = std::shared_ptr<MapSnapshot>(new MapSnapshot(*this));
  for (const std::string& id : delta.objects_removed()) next->objects_.erase(id);
  for (const std::string& id : delta.connections_removed()) {
    next->connections_.erase(id);
  }
  for (const std::string& id : delta.places_removed()) next->places_.erase(id);
  for (const v1::Place& place : delta.places_changed()) {
    next->places_[place.id()] = place;
  }
  for (const v1::Connection& c : delta.connections_changed()) {
    next->connections_[c.id()] = c;
  }
  for (const v1::ObjectInstance& o : delta.objects_changed()) {
    next->objects_[o.id()] = o;
  }
  if (topology != nullptr) next->topology_ = std::move(topology);
  if (gridmap != nullptr) *next->info_.mutable_gridmap() = *gridmap;
  next->info_.set_version(delta.version());
  *next->info_.mutable_updated() = delta.time();
  next->info_.set_has_topology(next->topology_ != nullptr);
  next->BuildIndexes();
  return next;
}

void MapSnapshot::BuildIndexes() {
  name_index_.clear();
  vertex_places_.clear();
  virtual_places_.clear();
  drawn_places_.clear();
  place_connections_.clear();
  for (const auto& [id, place] : places_) {
    for (const v1::Word& word : place.words()) {
      for (std::string& key : NameKeys(word.text())) {
        // One entry per (key, place) even when two words share a key.
        auto range = name_index_.equal_range(key);
        // (C++17 lambdas cannot capture a structured binding.)
        const std::string& place_id = id;
        const bool present = std::any_of(range.first, range.second,
                                         [&](const auto& e) { return e.second == place_id; });
        if (!present) name_index_.emplace(std::move(key), id);
      }
    }
    if (place.kind() == v1::PLACE_KIND_VIRTUAL) {
      virtual_places_.push_back(&place);
    } else if (place.vertices().empty()) {
      drawn_places_.push_back(&place);
    }
    for (int k : place.vertices()) {
      if (k <= 0 || k > 65535) continue;
      if (vertex_places_.size() <= static_cast<size_t>(k)) {
        vertex_places_.resize(k + 1, nullptr);
      }
      vertex_places_[k] = &place;
    }
  }
  // Smallest first, so the most specific polygon wins.
  auto by_area = [](const v1::Place* a, const v1::Place* b) {
    return a->area() < b->area();
  };
  std::sort(virtual_places_.begin(), virtual_places_.end(), by_area);
  std::sort(drawn_places_.begin(), drawn_places_.end(), by_area);
  for (const auto& [id, connection] : connections_) {
    place_connections_.emplace(connection.place_a(), id);
    if (connection.place_b() != connection.place_a()) {
      place_connections_.emplace(connection.place_b(), id);
    }
  }
  info_.set_place_count(static_cast<int>(places_.size()));
  info_.set_connection_count(static_cast<int>(connections_.size()));
  info_.set_object_count(static_cast<int>(objects_.size()));
}

const v1::Place* MapSnapshot::FindPlace(absl::string_view id) const {
  auto it = places_.find(std::string(id));
  return it == places_.end() ? nullptr : &it->second;
}

const v1::Connection* MapSnapshot::FindConnection(absl::string_view id) const {
  auto it = connections_.find(std::string(id));
  return it == connections_.end() ? nullptr : &it->second;
}

const v1::ObjectInstance* MapSnapshot::FindObject(absl::string_view id) const {
  auto it = objects_.find(std::string(id));
  return it == objects_.end() ? nullptr : &it->second;
}

std::vector<const v1::Place*> MapSnapshot::FindPlacesByName(
    absl::string_view name) const {
  std::set<std::string> ids;
  for (const std::string& key : NameKeys(name)) {
    auto range = name_index_.equal_range(key);
    for (auto it = range.first; it != range.second; ++it) ids.insert(it->second);
  }
  std::vector<const v1::Place*> found;
  for (const std::string& id : ids) found.push_back(FindPlace(id));
  return found;
}

absl::StatusOr<const v1::Place*> MapSnapshot::ResolvePlace(
    absl::string_view ref) const {
  if (const v1::Place* place = FindPlace(ref)) return place;
  std::vector<const v1::Place*> found = FindPlacesByName(ref);
  if (found.empty()) {
    return absl::NotFoundError(
        absl::StrCat("no place called '", ref, "' on map ", info_.name()));
  }
  if (found.size() > 1) {
    std::vector<std::string> candidates;
    for (const v1::Place* place : found) {
      candidates.push_back(absl::StrCat(place->id(), " (", DisplayName(*place), ")"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("'", ref, "' names ", found.size(),
                     " places: ", absl::StrJoin(candidates, ", ")));
  }
  return found.front();
}

const v1::Place* MapSnapshot::PlaceAt(Vec2 p) const {
  for (const v1::Place* place : virtual_places_) {
    if (PointInPolygon(ToVecs(place->polygon()), p)) return place;
  }
  if (topology_ != nullptr) {
    if (const v1::Place* place = PlaceOfVertex(topology_->VertexNear(p, 0.3))) {
      return place;
    }
  }
  for (const v1::Place* place : drawn_places_) {
    if (PointInPolygon(ToVecs(place->polygon()), p)) return place;
  }
  return nullptr;
}

const v1::Place* MapSnapshot::PlaceOfVertex(int k) const {
  if (k <= 0 || static_cast<size_t>(k) >= vertex_places_.size()) return nullptr;
  return vertex_places_[k];
}

std::vector<const v1::Connection*> MapSnapshot::ConnectionsOf(
    absl::string_view place_id) const {
  std::vector<const v1::Connection*> out;
  auto range = place_connections_.equal_range(std::string(place_id));
  for (auto it = range.first; it != range.second; ++it) {
    out.push_back(FindConnection(it->second));
  }
  std::sort(out.begin(), out.end(),
            [](const v1::Connection* a, const v1::Connection* b) {
              return a->id() < b->id();
            });
  return out;
}

std::vector<const v1::Place*> MapSnapshot::Unnamed() const {
  std::vector<const v1::Place*> out;
  for (const auto& [id, place] : places_) {
    if (place.words().empty()) out.push_back(&place);
  }
  return out;
}

std::string DisplayName(const v1::Place& place) {
  for (const v1::Word& word : place.words()) {
    if (word.role() == v1::WORD_ROLE_NAME && word.confirmed()) return word.text();
  }
  for (const v1::Word& word : place.words()) {
    if (word.role() == v1::WORD_ROLE_NAME) return word.text();
  }
  if (!place.words().empty()) return place.words(0).text();
  return place.id();
}

std::string PlaceInWords(const v1::Place& place) {
  if (place.words().empty()) {
    const char* kind = place.kind() == v1::PLACE_KIND_CORRIDOR ? "corridor"
                       : place.kind() == v1::PLACE_KIND_VIRTUAL ? "spot"
                                                                : "room";
    return absl::StrCat("the unnamed ", kind, " ", place.id());
  }
  const std::string name = DisplayName(place);
  // Proper names and codes stand alone; common nouns take an article.
  const bool proper = std::isupper(static_cast<unsigned char>(name[0])) ||
                      name.find('\'') != std::string::npos ||
                      std::any_of(name.begin(), name.end(), [](char c) {
                        return std::isdigit(static_cast<unsigned char>(c)) ||
                               std::isupper(static_cast<unsigned char>(c));
                      });
  return proper ? name : "the " + name;
}

}  // namespace hyselam::map
