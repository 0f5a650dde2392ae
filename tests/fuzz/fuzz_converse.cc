#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "server/core/options.h"
#include "server/core/server_context.h"
#include "server/handlers/conversation_handlers.h"
#include "server/handlers/map_handlers.h"
#include "server/handlers/place_handlers.h"
#include "server/handlers/robot_handlers.h"
#include "storage/store.h"
#include "tests/fuzz/fuzz_targets.h"

namespace hyselam::fuzz {
namespace {

// A server's context on an in-memory SQLite database.
struct Server {
  Server() {
    auto opened = storage::OpenSqliteStore(":memory:");
    if (!opened.ok()) std::abort();
    store = std::move(*opened);
    maps = std::make_unique<core::MapRegistry>(store.get());
    robots = std::make_unique<core::RobotRegistry>(store.get(), maps.get());
    if (!maps->LoadAll().ok() || !robots->LoadAll().ok()) std::abort();
    context.config = core::WithDefaults(config::ServerConfig());
    events = std::make_unique<core::EventHub>(
        context.config.limits().watch_buffer());
    events->Attach(maps.get(), robots.get());
    auto created = core::LocalizationRegistry::Create(
        store.get(), context.config.localization());
    if (!created.ok()) std::abort();
    localization = std::move(*created);
    dictionary = std::make_unique<core::ObjectDictionary>(store.get());
    context.dictionary = dictionary.get();
    context.maps = maps.get();
    context.robots = robots.get();
    context.events = events.get();
    context.localization = localization.get();
  }

  std::unique_ptr<storage::Store> store;
  std::unique_ptr<core::MapRegistry> maps;
  std::unique_ptr<core::RobotRegistry> robots;
  std::unique_ptr<core::EventHub> events;
  std::unique_ptr<core::LocalizationRegistry> localization;
  std::unique_ptr<core::ObjectDictionary> dictionary;
  core::ServerContext context;
};

// The floor must build: anything else is a bug in this harness.
void Check(const absl::Status& status, const char* what) {
  if (status.ok()) return;
  std::fprintf(stderr, "%s: %s\n", what, status.ToString().c_str());
  std::abort();
}

v1::Polygon Rectangle(double x0, double y0, double x1, double y1) {
  v1::Polygon polygon;
  for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) {
    v1::Point2* point = polygon.add_points();
    point->set_x(x);
    point->set_y(y);
  }
  return polygon;
}

// A corridor along +x with three rooms on its left and two on its right,
// one of them named, each behind a door; robot r1 at the corridor's start
// facing +x.
void MakeFloor(core::ServerContext& c, const std::string& map) {
  v1::CreateMapRequest create;
  create.set_name(map);
  Check(handlers::HandleCreateMap(c, create).status(), "CreateMap");
  auto add = [&](const std::string& name, v1::Polygon polygon,
                 v1::PlaceKind kind) {
    v1::AddPlaceRequest request;
    request.set_map(map);
    request.set_name(name);
    *request.mutable_polygon() = std::move(polygon);
    request.set_kind(kind);
    auto added = handlers::HandleAddPlace(c, request);
    Check(added.status(), "AddPlace");
    return added->place().id();
  };
  const std::string corridor =
      add("corridor", Rectangle(0, 0, 20, 2), v1::PLACE_KIND_CORRIDOR);
  struct Room {
    double x0, y0, x1, y1;
    const char* name;
  };
  const std::vector<Room> rooms = {{0, 2, 4, 6, "r-a"},
                                   {4, 2, 8, 6, "r-b"},
                                   {8, 2, 12, 6, "kitchen"},
                                   {0, -4, 5, 0, "r-c"},
                                   {5, -4, 10, 0, "r-d"}};
  for (const Room& room : rooms) {
    const std::string id =
        add(room.name, Rectangle(room.x0, room.y0, room.x1, room.y1),
            v1::PLACE_KIND_ROOM);
    if (std::string(room.name).rfind("r-", 0) == 0) {
      v1::RemoveNameRequest remove;
      remove.set_map(map);
      remove.set_place(id);
      remove.set_text(room.name);
      Check(handlers::HandleRemoveName(c, remove).status(), "RemoveName");
    }
    v1::ConnectRequest connect;
    connect.set_map(map);
    connect.set_place_a(corridor);
    connect.set_place_b(id);
    connect.mutable_door()->set_x((room.x0 + room.x1) / 2);
    connect.mutable_door()->set_y(room.y0 > 0 ? room.y0 : room.y1);
    connect.set_width(0.9);
    Check(handlers::HandleConnect(c, connect).status(), "Connect");
  }
  v1::ReportPoseRequest pose;
  pose.set_map(map);
  pose.set_robot("r1");
  pose.set_register_if_missing(true);
  pose.mutable_pose()->set_x(0.5);
  pose.mutable_pose()->set_y(1);
  Check(handlers::HandleReportPose(c, pose).status(), "ReportPose");
}

}  // namespace

void FuzzConverse(const uint8_t* data, size_t size) {
  // A fresh server per input (an in-memory database is cheap): nothing one
  // input learns (object types, robot poses, open asks) reaches the next,
  // so every crash reproduces from its own bytes.
  Server server;
  core::ServerContext& c = server.context;
  const std::string map = "office";
  MakeFloor(c, map);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> messages = absl::StrSplit(bytes, "\n---\n");
  if (messages.size() > 4) messages.resize(4);
  for (const std::string& message : messages) {
    v1::ConverseRequest request;
    request.set_map(map);
    request.set_robot("r1");
    request.set_user("ana");
    request.set_text(message);
    const absl::Status status = handlers::HandleConverse(c, request).status();
    // Refusals are answers; these codes mean the server itself went wrong.
    if (absl::IsInternal(status) || absl::IsUnknown(status) ||
        absl::IsDataLoss(status)) {
      Check(status, "Converse");
    }
  }
}

}  // namespace hyselam::fuzz
