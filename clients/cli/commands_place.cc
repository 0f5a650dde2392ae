// place add | show | list | find | at | rename | alias | unalias | delete,
// connect, disconnect, neighbours, route, unnamed, confirm

#include <iostream>

#include "absl/strings/str_format.h"
#include "clients/cli/cli.h"
#include "clients/cli/format.h"
#include "hyselam/v1/place_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

bool ParsePolygon(const std::string& text, v1::Polygon* polygon) {
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(';', start);
    if (end == std::string::npos) end = text.size();
    const std::string point = text.substr(start, end - start);
    if (!point.empty()) {
      double x, y;
      if (!ParsePoint(point, "a polygon point", &x, &y)) return false;
      v1::Point2* p = polygon->add_points();
      p->set_x(x);
      p->set_y(y);
    }
    start = end + 1;
  }
  return true;
}

// Prints a response holding one place: JSON, or its details.
template <typename Response>
int PrintPlace(Cli& cli, const grpc::Status& status, const Response& response) {
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << PlaceDetails(response.place());
  return kOk;
}

int PlaceAdd(Cli& cli, const Args& args) {
  v1::AddPlaceRequest request;
  request.set_map(args.positional[0]);
  auto name = args.Option("name");
  auto polygon = args.Option("polygon");
  if (!name || !polygon) {
    std::cerr << "error: place add needs --name and --polygon\n";
    return kUsage;
  }
  request.set_name(*name);
  for (const std::string& alias : args.All("alias")) request.add_aliases(alias);
  if (!ParsePolygon(*polygon, request.mutable_polygon())) return kUsage;
  if (auto kind = args.Option("kind")) {
    if (*kind == "room") request.set_kind(v1::PLACE_KIND_ROOM);
    else if (*kind == "corridor") request.set_kind(v1::PLACE_KIND_CORRIDOR);
    else if (*kind == "virtual") request.set_kind(v1::PLACE_KIND_VIRTUAL);
    else {
      std::cerr << "error: --kind is room, corridor or virtual\n";
      return kUsage;
    }
  }
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::AddPlaceResponse response;
  return PrintPlace(cli, stub->AddPlace(cli.Context().get(), request, &response), response);
}

int PlaceShow(Cli& cli, const Args& args) {
  v1::GetPlaceRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::GetPlaceResponse response;
  return PrintPlace(cli, stub->GetPlace(cli.Context().get(), request, &response), response);
}

int PlaceList(Cli& cli, const Args& args) {
  v1::ListPlacesRequest request;
  request.set_map(args.positional[0]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::ListPlacesResponse response;
  grpc::Status status = stub->ListPlaces(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    for (const v1::Place& place : response.places()) std::cout << PlaceLine(place) << "\n";
  }
  return kOk;
}

int PlaceFind(Cli& cli, const Args& args) {
  v1::FindPlacesRequest request;
  request.set_map(args.positional[0]);
  request.set_name(args.positional[1]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::FindPlacesResponse response;
  grpc::Status status = stub->FindPlaces(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    if (response.places().empty()) {
      std::cerr << "no place called '" << args.positional[1] << "'\n";
      return kFailed;
    }
    for (const v1::Place& place : response.places()) std::cout << PlaceLine(place) << "\n";
  }
  return response.places().empty() ? kFailed : kOk;
}

int PlaceAt(Cli& cli, const Args& args) {
  v1::PlaceAtRequest request;
  request.set_map(args.positional[0]);
  double x, y;
  if (!ParseDouble(args.positional[1], "X", &x) || !ParseDouble(args.positional[2], "Y", &y)) {
    return kUsage;
  }
  request.set_x(x);
  request.set_y(y);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::PlaceAtResponse response;
  grpc::Status status = stub->PlaceAt(cli.Context().get(), request, &response);
  if (status.error_code() == grpc::StatusCode::NOT_FOUND &&
      status.error_message().rfind("no place at", 0) == 0) {
    std::cerr << absl::StrFormat("no place at (%g, %g)\n", x, y);
    return kFailed;
  }
  return PrintPlace(cli, status, response);
}

int PlaceRename(Cli& cli, const Args& args) {
  v1::RenamePlaceRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  request.set_name(args.positional[2]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::RenamePlaceResponse response;
  return PrintPlace(cli, stub->RenamePlace(cli.Context().get(), request, &response), response);
}

int PlaceAlias(Cli& cli, const Args& args) {
  v1::AddNameRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  request.set_text(args.positional[2]);
  request.set_role(v1::WORD_ROLE_ALIAS);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::AddNameResponse response;
  return PrintPlace(cli, stub->AddName(cli.Context().get(), request, &response), response);
}

int PlaceUnalias(Cli& cli, const Args& args) {
  v1::RemoveNameRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  request.set_text(args.positional[2]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::RemoveNameResponse response;
  return PrintPlace(cli, stub->RemoveName(cli.Context().get(), request, &response), response);
}

int PlaceSplit(Cli& cli, const Args& args) {
  v1::SplitPlaceRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::SplitPlaceResponse response;
  grpc::Status status = stub->SplitPlace(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    for (const v1::Place& place : response.places()) std::cout << PlaceLine(place) << "\n";
  }
  return kOk;
}

int PlaceDelete(Cli& cli, const Args& args) {
  v1::DeletePlaceRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::DeletePlaceResponse response;
  grpc::Status status = stub->DeletePlace(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << "deleted " << args.positional[1] << "\n";
  return kOk;
}

int Connect(Cli& cli, const Args& args) {
  v1::ConnectRequest request;
  request.set_map(args.positional[0]);
  request.set_place_a(args.positional[1]);
  request.set_place_b(args.positional[2]);
  if (auto door = args.Option("door")) {
    double x, y;
    if (!ParsePoint(*door, "--door", &x, &y)) return kUsage;
    request.mutable_door()->set_x(x);
    request.mutable_door()->set_y(y);
  }
  if (auto width = args.Option("width")) {
    double value;
    if (!ParseDouble(*width, "--width", &value)) return kUsage;
    request.set_width(value);
  }
  request.set_virtual_opening(args.Flag("virtual"));
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::ConnectResponse response;
  grpc::Status status = stub->Connect(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    const v1::Connection& c = response.connection();
    std::cout << absl::StrFormat("%s  %s <-> %s  door (%.2f, %.2f)\n", c.id(), c.place_a(),
                                 c.place_b(), c.door().center().x(), c.door().center().y());
  }
  return kOk;
}

int Disconnect(Cli& cli, const Args& args) {
  v1::DisconnectRequest request;
  request.set_map(args.positional[0]);
  request.set_connection(args.positional[1]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::DisconnectResponse response;
  grpc::Status status = stub->Disconnect(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << "removed " << args.positional[1] << "\n";
  return kOk;
}

int Neighbours(Cli& cli, const Args& args) {
  v1::NeighboursRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::NeighboursResponse response;
  grpc::Status status = stub->Neighbours(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    for (const v1::Neighbour& n : response.neighbours()) {
      std::cout << PlaceLine(n.place())
                << absl::StrFormat("  via %s at (%.2f, %.2f)\n", n.connection().id(),
                                   n.connection().door().center().x(),
                                   n.connection().door().center().y());
    }
  }
  return kOk;
}

int Route(Cli& cli, const Args& args) {
  v1::RouteRequest request;
  request.set_map(args.positional[0]);
  request.set_from(args.positional[1]);
  request.set_to(args.positional[2]);
  request.set_allow_closed_doors(args.Flag("through-closed"));
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::RouteResponse response;
  grpc::Status status = stub->Route(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  for (const v1::RouteStep& step : response.steps()) {
    if (step.has_via()) {
      std::cout << absl::StrFormat("  door (%.2f, %.2f) at %.1f m\n",
                                   step.via().door().center().x(),
                                   step.via().door().center().y(), step.distance());
    }
    std::cout << PlaceLabel(step.place()) << " (" << step.place().id() << ")\n";
  }
  std::cout << absl::StrFormat("%.1f m\n", response.length());
  if (!response.instructions().empty()) std::cout << response.instructions() << "\n";
  return kOk;
}

int Unnamed(Cli& cli, const Args& args) {
  v1::ListUnnamedRequest request;
  request.set_map(args.positional[0]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::ListUnnamedResponse response;
  grpc::Status status = stub->ListUnnamed(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    if (response.places().empty()) std::cout << "every place has a name\n";
    for (const v1::Place& place : response.places()) std::cout << PlaceLine(place) << "\n";
  }
  return kOk;
}

int Confirm(Cli& cli, const Args& args) {
  v1::ConfirmNameRequest request;
  request.set_map(args.positional[0]);
  request.set_place(args.positional[1]);
  if (args.positional.size() > 2) request.set_text(args.positional[2]);
  auto stub = v1::PlaceService::NewStub(cli.channel());
  v1::ConfirmNameResponse response;
  return PrintPlace(cli, stub->ConfirmName(cli.Context().get(), request, &response), response);
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"place add",
                     "MAP --name NAME --polygon \"x,y;x,y;...\" [--alias A]... [--kind K]",
                     "add a place drawn by hand", 1, 1, {"name", "polygon", "alias", "kind"},
                     {}, PlaceAdd}),
    RegisterCommand({"place show", "MAP PLACE", "show a place", 2, 2, {}, {}, PlaceShow}),
    RegisterCommand({"place list", "MAP", "list the places of a map", 1, 1, {}, {}, PlaceList}),
    RegisterCommand({"place find", "MAP NAME", "find places by name or alias", 2, 2, {}, {},
                     PlaceFind}),
    RegisterCommand({"place at", "MAP X Y", "the place at a position (map frame, metres)", 3,
                     3, {}, {}, PlaceAt}),
    RegisterCommand({"place rename", "MAP PLACE NAME", "give a place a new name", 3, 3, {}, {},
                     PlaceRename}),
    RegisterCommand({"place alias", "MAP PLACE ALIAS", "add an alias to a place", 3, 3, {},
                     {}, PlaceAlias}),
    RegisterCommand({"place unalias", "MAP PLACE WORD", "remove a name or alias", 3, 3, {},
                     {}, PlaceUnalias}),
    RegisterCommand({"place split", "MAP PLACE",
                     "split a place a merge made of several Gr2To vertices back into them", 2,
                     2, {}, {}, PlaceSplit}),
    RegisterCommand({"place delete", "MAP PLACE", "delete a place and its connections", 2, 2,
                     {}, {}, PlaceDelete}),
    RegisterCommand({"connect", "MAP A B [--door X,Y] [--width W] [--virtual]",
                     "connect two places through a door", 3, 3, {"door", "width"},
                     {"virtual"}, Connect}),
    RegisterCommand({"disconnect", "MAP CONNECTION", "remove a connection", 2, 2, {}, {},
                     Disconnect}),
    RegisterCommand({"neighbours", "MAP PLACE", "the places connected to a place", 2, 2, {},
                     {}, Neighbours}),
    RegisterCommand({"route", "MAP FROM TO [--through-closed]",
                     "the shortest route between two places", 3, 3, {}, {"through-closed"},
                     Route}),
    RegisterCommand({"unnamed", "MAP", "the places that have no name yet", 1, 1, {}, {},
                     Unnamed}),
    RegisterCommand({"confirm", "MAP PLACE [WORD]", "confirm a merged name", 2, 3, {}, {},
                     Confirm}),
};

}  // namespace
}  // namespace hyselam::cli
