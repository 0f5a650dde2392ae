// map create | list | show | delete | upload | download | render

#include <filesystem>
#include <iostream>

#include "clients/cli/cli.h"
#include "clients/cli/format.h"
#include "hyselam/v1/map_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

namespace fs = std::filesystem;

int MapCreate(Cli& cli, const Args& args) {
  auto stub = v1::MapService::NewStub(cli.channel());
  v1::CreateMapRequest request;
  request.set_name(args.positional[0]);
  request.set_description(args.Option("description").value_or(""));
  v1::CreateMapResponse response;
  grpc::Status status = stub->CreateMap(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << MapLine(response.map()) << "\n";
  return kOk;
}

int MapList(Cli& cli, const Args&) {
  auto stub = v1::MapService::NewStub(cli.channel());
  v1::ListMapsResponse response;
  grpc::Status status =
      stub->ListMaps(cli.Context().get(), v1::ListMapsRequest(), &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    if (response.maps().empty()) std::cout << "no maps\n";
    for (const v1::MapInfo& map : response.maps()) std::cout << MapLine(map) << "\n";
  }
  return kOk;
}

int MapShow(Cli& cli, const Args& args) {
  auto stub = v1::MapService::NewStub(cli.channel());
  v1::GetMapRequest request;
  request.set_map(args.positional[0]);
  request.set_include_contents(args.Flag("contents"));
  v1::GetMapResponse response;
  grpc::Status status = stub->GetMap(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  std::cout << MapDetails(response.map());
  for (const v1::Place& place : response.contents().places()) {
    std::cout << "  " << PlaceLine(place) << "\n";
  }
  return kOk;
}

int MapDelete(Cli& cli, const Args& args) {
  auto stub = v1::MapService::NewStub(cli.channel());
  v1::DeleteMapRequest request;
  request.set_map(args.positional[0]);
  v1::DeleteMapResponse response;
  grpc::Status status = stub->DeleteMap(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << "deleted " << args.positional[0] << "\n";
  return kOk;
}

// The `image:` a ROS map YAML names, or "" when it names none.
std::string YamlImage(const std::string& yaml) {
  size_t at = yaml.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a byte order mark
  while (at < yaml.size()) {
    size_t end = yaml.find('\n', at);
    if (end == std::string::npos) end = yaml.size();
    std::string line = yaml.substr(at, end - at);
    at = end + 1;
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 5, "image") != 0) continue;
    // "image:" or "image :".
    const size_t colon = line.find_first_not_of(" \t", start + 5);
    if (colon == std::string::npos || line[colon] != ':') continue;
    std::string value = line.substr(colon + 1);
    if (size_t hash = value.find('#'); hash != std::string::npos) value.resize(hash);
    const size_t first = value.find_first_not_of(" \t\"'");
    const size_t last = value.find_last_not_of(" \t\r\"'");
    if (first == std::string::npos) return "";
    return value.substr(first, last - first + 1);
  }
  return "";
}

int MapUpload(Cli& cli, const Args& args) {
  const std::string& path = args.positional[1];
  v1::UploadHeader header;
  header.set_map(args.positional[0]);
  header.set_file_name(fs::path(path).filename().string());
  std::string data;
  const std::string extension = fs::path(path).extension().string();
  if (extension == ".yaml" || extension == ".yml") {
    std::string yaml;
    if (!ReadFile(path, &yaml)) return kFailed;
    const std::string image = YamlImage(yaml);
    if (image.empty()) return cli.Fail(path + " names no image");
    const fs::path image_path =
        fs::path(image).is_absolute() ? fs::path(image) : fs::path(path).parent_path() / image;
    if (!ReadFile(image_path.string(), &data)) return kFailed;
    header.set_yaml(yaml);
    header.set_image_file_name(fs::path(image).filename().string());
  } else if (!ReadFile(path, &data)) {
    return kFailed;
  }
  if (auto resolution = args.Option("resolution")) {
    double value;
    if (!ParseDouble(*resolution, "--resolution", &value)) return kUsage;
    header.set_resolution(value);
  }
  if (auto origin = args.Option("origin")) {
    double x, y;
    if (!ParsePoint(*origin, "--origin", &x, &y)) return kUsage;
    header.mutable_origin()->set_x(x);
    header.mutable_origin()->set_y(y);
  }
  header.set_skip_segmentation(args.Flag("no-segment"));
  header.set_total_bytes(static_cast<int64_t>(data.size()));

  auto stub = v1::MapService::NewStub(cli.channel());
  auto context = cli.Context(600);
  auto stream = stub->UploadGridmap(context.get());
  v1::UploadGridmapRequest request;
  *request.mutable_header() = header;
  bool sent = stream->Write(request);
  constexpr size_t kChunk = 1 << 20;
  for (size_t at = 0; sent && at < data.size(); at += kChunk) {
    request.set_chunk(data.substr(at, kChunk));
    sent = stream->Write(request);
  }
  stream->WritesDone();
  ProgressBar bar;
  v1::UploadGridmapResponse response;
  v1::UploadResult result;
  bool have_result = false;
  while (stream->Read(&response)) {
    if (response.has_progress()) {
      bar.Update(response.progress().stage(), response.progress().percent());
    } else if (response.has_result()) {
      result = response.result();
      have_result = true;
    }
  }
  bar.Done();
  grpc::Status status = stream->Finish();
  if (!status.ok()) return cli.Fail(status);
  if (!have_result) return cli.Fail("the server sent no result");
  if (cli.json()) {
    cli.PrintJson(result);
  } else {
    std::cout << "uploaded " << path << " to " << result.map().name() << ": "
              << result.places() << " places, " << result.doors() << " doors";
    if (result.names_kept() > 0) std::cout << ", " << result.names_kept() << " names kept";
    std::cout << " (version " << result.map().version() << ")\n";
    for (const std::string& name : result.names_dropped()) {
      std::cout << "  name no longer on any place: " << name << "\n";
    }
  }
  return kOk;
}

int MapDownload(Cli& cli, const Args& args) {
  auto stub = v1::MapService::NewStub(cli.channel());
  v1::DownloadGridmapRequest request;
  request.set_map(args.positional[0]);
  auto context = cli.Context(600);
  auto reader = stub->DownloadGridmap(context.get(), request);
  v1::DownloadGridmapResponse message;
  v1::GridmapInfo info;
  std::string yaml, data;
  while (reader->Read(&message)) {
    if (message.has_info()) info = message.info();
    else if (message.part_case() == v1::DownloadGridmapResponse::kYaml) yaml = message.yaml();
    else data.append(message.chunk());
  }
  grpc::Status status = reader->Finish();
  if (!status.ok()) return cli.Fail(status);
  const fs::path out(args.positional[1]);
  std::vector<std::string> written;
  if (!yaml.empty()) {
    // The YAML and its image, side by side, the YAML naming the image.
    const bool out_is_yaml = out.extension() == ".yaml" || out.extension() == ".yml";
    fs::path image_path = out;
    fs::path yaml_path = out;
    const std::string encoding = info.image_encoding().empty() ? "pgm" : info.image_encoding();
    if (out_is_yaml) image_path.replace_extension("." + encoding);
    else yaml_path += ".yaml";
    const std::string old_image = YamlImage(yaml);
    const size_t at = yaml.find(old_image);
    if (!old_image.empty() && at != std::string::npos) {
      yaml.replace(at, old_image.size(), image_path.filename().string());
    }
    if (!WriteFile(yaml_path.string(), yaml) || !WriteFile(image_path.string(), data)) {
      return kFailed;
    }
    written = {yaml_path.string(), image_path.string()};
  } else {
    if (!WriteFile(out.string(), data)) return kFailed;
    written = {out.string()};
  }
  if (cli.json()) {
    cli.PrintJson(info);
  } else {
    for (const std::string& file : written) std::cout << "wrote " << file << "\n";
  }
  return kOk;
}

int MapRender(Cli& cli, const Args& args) {
  auto stub = v1::MapService::NewStub(cli.channel());
  v1::RenderMapRequest request;
  request.set_map(args.positional[0]);
  request.set_draw_voronoi(args.Flag("voronoi"));
  v1::RenderMapResponse response;
  grpc::Status status = stub->RenderMap(cli.Context(120).get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (!WriteFile(args.positional[1], response.png())) return kFailed;
  if (!cli.json()) std::cout << "wrote " << args.positional[1] << "\n";
  else std::cout << "{\"file\": \"" << args.positional[1] << "\"}\n";
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"map create", "NAME [--description TEXT]", "create an empty map", 1, 1,
                     {"description"}, {}, MapCreate}),
    RegisterCommand({"map list", "", "list the maps", 0, 0, {}, {}, MapList}),
    RegisterCommand({"map show", "MAP [--contents]", "show a map (and its places)", 1, 1, {},
                     {"contents"}, MapShow}),
    RegisterCommand({"map delete", "MAP", "delete a map and everything on it", 1, 1, {}, {},
                     MapDelete}),
    RegisterCommand({"map upload", "MAP FILE [--resolution R] [--origin X,Y] [--no-segment]",
                     "upload a gridmap (ROS YAML, PGM/PNG, OctoMap .bt/.ot)", 2, 2,
                     {"resolution", "origin"}, {"no-segment"}, MapUpload}),
    RegisterCommand({"map download", "MAP OUT", "download the stored gridmap", 2, 2, {}, {},
                     MapDownload}),
    RegisterCommand({"map render", "MAP OUT.png [--voronoi]",
                     "draw the map's places, doors, walls and names", 2, 2, {}, {"voronoi"},
                     MapRender}),
};

}  // namespace
}  // namespace hyselam::cli
