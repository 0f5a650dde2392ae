// object add | show | locate | near | move | remove, objects, dictionary

#include <iostream>
#include <map>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "clients/cli/cli.h"
#include "clients/cli/format.h"
#include "hyselam/v1/object_service.grpc.pb.h"
#include "hyselam/v1/place_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

const std::map<std::string, v1::RelationWord>& RelationWords() {
  static const auto* words = new std::map<std::string, v1::RelationWord>{
      {"on", v1::RELATION_ON},         {"over", v1::RELATION_OVER},
      {"in", v1::RELATION_IN},         {"inside", v1::RELATION_INSIDE},
      {"left", v1::RELATION_LEFT},     {"right", v1::RELATION_RIGHT},
      {"top", v1::RELATION_TOP},       {"next-to", v1::RELATION_NEXT_TO},
      {"near", v1::RELATION_NEAR},     {"under", v1::RELATION_UNDER},
      {"behind", v1::RELATION_BEHIND}, {"in-front-of", v1::RELATION_IN_FRONT_OF},
  };
  return *words;
}

std::string ObjectLine(const v1::ObjectInstance& object) {
  std::string line = absl::StrFormat("%s  %s (%s)", object.id(), object.name(), object.type());
  if (object.has_position()) {
    absl::StrAppend(&line, absl::StrFormat(" at (%.2f, %.2f)", object.position().x(),
                                           object.position().y()));
  }
  return line;
}

// Builds relations from --in PLACE and --rel WORD:OBJECT, resolving names to
// ids on the server. Returns false (after printing why) on failure.
bool Relations(Cli& cli, const Args& args, const std::string& map,
               google::protobuf::RepeatedPtrField<v1::Relation>* relations, int* code) {
  if (auto place = args.Option("in")) {
    v1::GetPlaceRequest request;
    request.set_map(map);
    request.set_place(*place);
    v1::GetPlaceResponse response;
    grpc::Status status =
        v1::PlaceService::NewStub(cli.channel())->GetPlace(cli.Context().get(), request, &response);
    if (!status.ok()) {
      *code = cli.Fail(status);
      return false;
    }
    v1::Relation* relation = relations->Add();
    relation->set_word(v1::RELATION_AT);
    relation->set_place_id(response.place().id());
  }
  for (const std::string& text : args.All("rel")) {
    std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits(':', 1));
    auto word = parts.size() == 2 ? RelationWords().find(parts[0]) : RelationWords().end();
    if (word == RelationWords().end()) {
      std::vector<std::string> known;
      for (const auto& [name, value] : RelationWords()) known.push_back(name);
      std::cerr << "--rel takes WORD:OBJECT, WORD one of " << absl::StrJoin(known, ", ") << "\n";
      *code = kUsage;
      return false;
    }
    v1::GetObjectRequest request;
    request.set_map(map);
    request.set_object(parts[1]);
    v1::GetObjectResponse response;
    grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                              ->GetObject(cli.Context().get(), request, &response);
    if (!status.ok()) {
      *code = cli.Fail(status);
      return false;
    }
    v1::Relation* relation = relations->Add();
    relation->set_word(word->second);
    relation->set_object_id(response.object().id());
  }
  return true;
}

bool Position(const Args& args, v1::Point3* position, bool* given) {
  *given = false;
  if (auto at = args.Option("at")) {
    double x, y;
    if (!ParsePoint(*at, "--at", &x, &y)) return false;
    position->set_x(x);
    position->set_y(y);
    *given = true;
  }
  return true;
}

int ObjectAdd(Cli& cli, const Args& args) {
  v1::AddObjectRequest request;
  request.set_map(args.positional[0]);
  request.mutable_object()->set_name(args.positional[1]);
  if (auto type = args.Option("type")) request.mutable_object()->set_type(*type);
  request.mutable_object()->set_movable(args.Flag("fixed") ? 0 : 1);
  bool has_position = false;
  if (!Position(args, request.mutable_object()->mutable_position(), &has_position)) return kUsage;
  if (!has_position) request.mutable_object()->clear_position();
  int code = kOk;
  if (!Relations(cli, args, request.map(), request.mutable_object()->mutable_relations(), &code)) {
    return code;
  }
  v1::AddObjectResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->AddObject(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    std::cout << ObjectLine(response.object()) << "\n";
    if (response.new_dictionary_entry()) {
      std::cout << "  '" << response.object().type()
                << "' is new to the dictionary (not learned yet)\n";
    }
  }
  return kOk;
}

int ObjectShow(Cli& cli, const Args& args) {
  v1::GetObjectRequest request;
  request.set_map(args.positional[0]);
  request.set_object(args.positional[1]);
  v1::GetObjectResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->GetObject(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << ObjectLine(response.object()) << "\n";
  return kOk;
}

int Objects(Cli& cli, const Args& args) {
  v1::ListObjectsRequest request;
  request.set_map(args.positional[0]);
  if (auto place = args.Option("place")) request.set_place(*place);
  if (auto type = args.Option("type")) request.set_type(*type);
  v1::ListObjectsResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->ListObjects(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  if (response.objects().empty()) std::cout << "no objects\n";
  for (const v1::ObjectInstance& object : response.objects()) {
    std::cout << ObjectLine(object) << "\n";
  }
  return kOk;
}

int ObjectLocate(Cli& cli, const Args& args) {
  v1::LocateObjectRequest request;
  request.set_map(args.positional[0]);
  request.set_object(args.positional[1]);
  v1::LocateObjectResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->LocateObject(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  for (const v1::ObjectLocation& location : response.locations()) {
    std::cout << location.object().id() << "  " << location.sentence() << "\n";
  }
  return kOk;
}

int ObjectNear(Cli& cli, const Args& args) {
  v1::ObjectsNearRequest request;
  request.set_map(args.positional[0]);
  double x, y, radius = 2;
  if (!ParseDouble(args.positional[1], "X", &x) || !ParseDouble(args.positional[2], "Y", &y)) {
    return kUsage;
  }
  if (auto r = args.Option("radius")) {
    if (!ParseDouble(*r, "--radius", &radius)) return kUsage;
  }
  request.mutable_position()->set_x(x);
  request.mutable_position()->set_y(y);
  request.set_radius(radius);
  v1::ObjectsNearResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->ObjectsNear(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  if (response.objects().empty()) std::cout << "no objects near there\n";
  for (const v1::ObjectInstance& object : response.objects()) {
    std::cout << ObjectLine(object) << "\n";
  }
  return kOk;
}

int ObjectMove(Cli& cli, const Args& args) {
  v1::MoveObjectRequest request;
  request.set_map(args.positional[0]);
  request.set_object(args.positional[1]);
  bool has_position = false;
  if (!Position(args, request.mutable_position(), &has_position)) return kUsage;
  if (!has_position) request.clear_position();
  int code = kOk;
  if (!Relations(cli, args, request.map(), request.mutable_relations(), &code)) return code;
  v1::MoveObjectResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->MoveObject(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << ObjectLine(response.object()) << "\n";
  return kOk;
}

int ObjectRemove(Cli& cli, const Args& args) {
  v1::RemoveObjectRequest request;
  request.set_map(args.positional[0]);
  request.set_object(args.positional[1]);
  v1::RemoveObjectResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->RemoveObject(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << "removed\n";
  return kOk;
}

int Dictionary(Cli& cli, const Args&) {
  v1::ListDictionaryResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->ListDictionary(cli.Context().get(), v1::ListDictionaryRequest(),
                                             &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  for (const v1::GenericObject& entry : response.entries()) {
    std::cout << entry.type() << (entry.learned() ? "" : "  (not learned yet)");
    if (!entry.synonyms().empty()) std::cout << "  synonyms: " << absl::StrJoin(entry.synonyms(), ", ");
    if (!entry.categories().empty()) {
      std::cout << "  categories: " << absl::StrJoin(entry.categories(), ", ");
    }
    std::cout << "\n";
  }
  return kOk;
}

int DictionaryPut(Cli& cli, const Args& args) {
  v1::PutDictionaryEntryRequest request;
  v1::GenericObject* entry = request.mutable_entry();
  entry->set_type(args.positional[0]);
  for (const std::string& synonym : args.All("synonym")) entry->add_synonyms(synonym);
  for (const std::string& category : args.All("category")) entry->add_categories(category);
  entry->set_learned(!args.Flag("unlearned"));
  v1::PutDictionaryEntryResponse response;
  grpc::Status status = v1::ObjectService::NewStub(cli.channel())
                            ->PutDictionaryEntry(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else std::cout << "stored " << response.entry().type() << "\n";
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"object add",
                     "MAP NAME [--type T] [--in PLACE] [--rel WORD:OBJECT]... [--at X,Y] [--fixed]",
                     "add an object", 2, 2, {"type", "in", "rel", "at"}, {"fixed"}, ObjectAdd}),
    RegisterCommand({"object show", "MAP OBJECT", "show an object (id or name)", 2, 2, {}, {},
                     ObjectShow}),
    RegisterCommand({"objects", "MAP [--place PLACE] [--type TYPE]",
                     "list objects, of a place or a type (synonyms and categories count)", 1, 1,
                     {"place", "type"}, {}, Objects}),
    RegisterCommand({"object locate", "MAP WHAT", "where an object is, as a chain of relations",
                     2, 2, {}, {}, ObjectLocate}),
    RegisterCommand({"object near", "MAP X Y [--radius R]", "objects near a position", 3, 3,
                     {"radius"}, {}, ObjectNear}),
    RegisterCommand({"object move", "MAP OBJECT [--in PLACE] [--rel WORD:OBJECT]... [--at X,Y]",
                     "give an object new relations", 2, 2, {"in", "rel", "at"}, {}, ObjectMove}),
    RegisterCommand({"object remove", "MAP OBJECT", "remove an object", 2, 2, {}, {},
                     ObjectRemove}),
    RegisterCommand({"dictionary", "", "the object dictionary", 0, 0, {}, {}, Dictionary}),
    RegisterCommand({"dictionary put", "TYPE [--synonym S]... [--category C]... [--unlearned]",
                     "add or replace a dictionary entry", 1, 1, {"synonym", "category"},
                     {"unlearned"}, DictionaryPut}),
};

}  // namespace
}  // namespace hyselam::cli
