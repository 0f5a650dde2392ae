#include "clients/cli/format.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace hyselam::cli {

std::string KindName(v1::PlaceKind kind) {
  switch (kind) {
    case v1::PLACE_KIND_ROOM: return "room";
    case v1::PLACE_KIND_CORRIDOR: return "corridor";
    case v1::PLACE_KIND_VIRTUAL: return "virtual";
    default: return "place";
  }
}

std::string WordText(const v1::Word& word) {
  std::vector<std::string> notes;
  notes.push_back(word.role() == v1::WORD_ROLE_NAME ? "name" : "alias");
  notes.push_back(word.confirmed() ? "confirmed" : "unconfirmed");
  switch (word.source()) {
    case v1::WORD_SOURCE_HUMAN: notes.push_back("told"); break;
    case v1::WORD_SOURCE_MERGE:
      notes.push_back(absl::StrFormat("merged, confidence %.2f", word.confidence()));
      break;
    case v1::WORD_SOURCE_EDIT: notes.push_back("edited"); break;
    default: break;
  }
  return absl::StrCat("\"", word.text(), "\" (", absl::StrJoin(notes, ", "), ")");
}

std::string PlaceLabel(const v1::Place& place) {
  for (const v1::Word& word : place.words()) {
    if (word.role() == v1::WORD_ROLE_NAME) return word.text();
  }
  if (!place.words().empty()) return place.words(0).text();
  return "(unnamed)";
}

std::string PlaceLine(const v1::Place& place) {
  std::vector<std::string> aliases;
  for (const v1::Word& word : place.words()) {
    if (word.role() == v1::WORD_ROLE_ALIAS) aliases.push_back(word.text());
  }
  return absl::StrFormat("%s  %-20s %-8s %7.1f m2  centre (%.2f, %.2f)%s", place.id(),
                         PlaceLabel(place), KindName(place.kind()), place.area(),
                         place.center().x(), place.center().y(),
                         aliases.empty() ? "" : "  aka " + absl::StrJoin(aliases, ", "));
}

std::string PlaceDetails(const v1::Place& place) {
  std::string out = absl::StrCat(place.id(), "  ", PlaceLabel(place), "\n");
  absl::StrAppend(&out, "  kind     ", KindName(place.kind()),
                  place.category().empty() ? "" : " (" + place.category() + ")", "\n");
  for (const v1::Word& word : place.words()) {
    absl::StrAppend(&out, "  word     ", WordText(word), "\n");
  }
  absl::StrAppend(&out, absl::StrFormat("  area     %.2f m2\n  centre   (%.3f, %.3f)\n",
                                        place.area(), place.center().x(),
                                        place.center().y()));
  if (!place.vertices().empty()) {
    absl::StrAppend(&out, "  vertices ", absl::StrJoin(place.vertices(), " "), "\n");
  }
  int real = 0, glass = 0, open = 0;
  for (const v1::Wall& wall : place.walls()) {
    if (wall.existence() >= 0.75) ++real;
    else if (wall.existence() > 0.25) ++glass;
    else ++open;
  }
  absl::StrAppend(&out, absl::StrFormat("  walls    %d real, %d glass, %d virtual\n", real,
                                        glass, open));
  absl::StrAppend(&out, "  version  ", place.version(), "\n");
  return out;
}

std::string MapLine(const v1::MapInfo& map) {
  return absl::StrFormat("%s  %-20s v%-4d %3d places %3d connections %3d objects%s",
                         map.id(), map.name(), map.version(), map.place_count(),
                         map.connection_count(), map.object_count(),
                         map.has_gridmap() ? "  gridmap" : "");
}

std::string MapDetails(const v1::MapInfo& map) {
  std::string out = absl::StrCat(map.id(), "  ", map.name(), "\n");
  if (!map.description().empty()) absl::StrAppend(&out, "  ", map.description(), "\n");
  absl::StrAppend(&out, "  version      ", map.version(), "\n");
  absl::StrAppend(&out, "  places       ", map.place_count(), "\n");
  absl::StrAppend(&out, "  connections  ", map.connection_count(), "\n");
  absl::StrAppend(&out, "  objects      ", map.object_count(), "\n");
  if (map.has_gridmap()) {
    const v1::GridmapInfo& g = map.gridmap();
    absl::StrAppend(
        &out, absl::StrFormat("  gridmap      %dx%d cells at %.3f m, origin (%.2f, %.2f, "
                              "%.2f), revision %d\n",
                              g.width(), g.height(), g.resolution(), g.origin().x(),
                              g.origin().y(), g.origin().yaw(), g.revision()));
  }
  absl::StrAppend(&out, "  topology     ", map.has_topology() ? "yes" : "no", "\n");
  return out;
}

std::string PoseLine(const v1::RobotPose& pose) {
  return absl::StrFormat("map %s  pose (%.2f, %.2f, %.2f)  seq %d  place %s", pose.map_id(),
                         pose.pose().x(), pose.pose().y(), pose.pose().yaw(),
                         pose.sequence(), pose.place_id().empty() ? "(none)" : pose.place_id());
}

}  // namespace hyselam::cli
