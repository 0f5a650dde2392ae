// The SQLite implementation of Store: one connection in WAL mode, every
// mutation in its own BEGIN IMMEDIATE transaction.
//
// Rows keep the columns needed to find and join them, and the entity itself
// as a serialised API message, so the schema follows the data model without
// a column per proto field.

#include <mutex>

#include "absl/strings/str_cat.h"
#include "server/common/status_macros.h"
#include "server/common/time_util.h"
#include "storage/sqlite/migrations.h"
#include "storage/sqlite/sqlite_db.h"
#include "storage/store.h"

namespace hyselam::storage {
namespace {

using sqlite::Database;
using sqlite::Statement;

template <typename Message>
absl::StatusOr<Message> ParseBlob(const std::string& blob, const char* what) {
  Message message;
  if (!message.ParseFromString(blob)) {
    return absl::DataLossError(absl::StrCat("stored ", what, " is corrupt"));
  }
  return message;
}

class SqliteStore : public Store {
 public:
  explicit SqliteStore(std::unique_ptr<Database> db) : db_(std::move(db)) {}

  absl::Status CreateMap(const v1::MapInfo& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InTransaction([&]() -> absl::Status {
      ASSIGN_OR_RETURN(Statement exists,
                       db_->Prepare("SELECT id FROM maps WHERE id = ?1 OR name = ?2"));
      exists.Bind(1, info.id()).Bind(2, info.name());
      ASSIGN_OR_RETURN(bool taken, exists.Step());
      if (taken) {
        return absl::AlreadyExistsError(
            absl::StrCat("a map named '", info.name(), "' already exists"));
      }
      ASSIGN_OR_RETURN(Statement insert,
                       db_->Prepare("INSERT INTO maps (id, name, description, "
                                    "version, created_ns, updated_ns) VALUES "
                                    "(?1, ?2, ?3, ?4, ?5, ?5)"));
      insert.Bind(1, info.id())
          .Bind(2, info.name())
          .Bind(3, info.description())
          .Bind(4, info.version())
          .Bind(5, TimestampToNanos(info.created()));
      return insert.Run();
    });
  }

  absl::StatusOr<std::vector<v1::MapInfo>> ListMaps() override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare("SELECT id FROM maps ORDER BY name"));
    std::vector<std::string> ids;
    while (true) {
      ASSIGN_OR_RETURN(bool row, select.Step());
      if (!row) break;
      ids.push_back(select.ColumnText(0));
    }
    std::vector<v1::MapInfo> maps;
    for (const std::string& id : ids) {
      ASSIGN_OR_RETURN(v1::MapInfo info, ReadMapInfo(id));
      maps.push_back(std::move(info));
    }
    return maps;
  }

  absl::StatusOr<MapContents> LoadMap(absl::string_view map_id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    MapContents contents;
    ASSIGN_OR_RETURN(contents.info, ReadMapInfo(map_id));
    RETURN_IF_ERROR(ReadEntities<v1::Place>("places", map_id, &contents.places));
    RETURN_IF_ERROR(ReadEntities<v1::Connection>("connections", map_id,
                                                 &contents.connections));
    RETURN_IF_ERROR(
        ReadEntities<v1::ObjectInstance>("objects", map_id, &contents.objects));
    ASSIGN_OR_RETURN(Statement topology,
                     db_->Prepare("SELECT data FROM topologies WHERE map_id = ?1"));
    topology.Bind(1, map_id);
    ASSIGN_OR_RETURN(bool has_topology, topology.Step());
    if (has_topology) {
      ASSIGN_OR_RETURN(contents.topology,
                       ParseBlob<v1::Topology>(topology.ColumnBlob(0), "topology"));
    }
    return contents;
  }

  absl::Status DeleteMap(absl::string_view map_id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InTransaction([&]() -> absl::Status {
      RETURN_IF_ERROR(ReadMapVersion(map_id).status());
      // Children first: connections reference places.
      for (const char* table :
           {"connections", "objects", "places", "topologies", "gridmaps",
            "changes", "robot_poses", "visits", "descriptions", "signatures",
            "classifiers"}) {
        ASSIGN_OR_RETURN(
            Statement remove,
            db_->Prepare(absl::StrCat("DELETE FROM ", table, " WHERE map_id = ?1")));
        remove.Bind(1, map_id);
        RETURN_IF_ERROR(remove.Run());
      }
      ASSIGN_OR_RETURN(Statement remove,
                       db_->Prepare("DELETE FROM maps WHERE id = ?1"));
      remove.Bind(1, map_id);
      return remove.Run();
    });
  }

  absl::StatusOr<v1::MapDelta> CommitMapChange(absl::string_view map_id,
                                               MapChange change) override {
    std::lock_guard<std::mutex> lock(mutex_);
    int64_t new_version = 0;
    RETURN_IF_ERROR(InTransaction([&]() -> absl::Status {
      ASSIGN_OR_RETURN(const int64_t version, ReadMapVersion(map_id));
      if (version != change.base_version) {
        return absl::AbortedError(absl::StrCat(
            "the map changed meanwhile (version ", version, ", change made on ",
            change.base_version, ")"));
      }
      new_version = version + 1;
      const int64_t now = NowNanos();
      v1::MapDelta& delta = change.delta;
      delta.set_version(new_version);
      if (!IsSet(delta.time())) *delta.mutable_time() = NanosToTimestamp(now);

      for (v1::Place& place : *delta.mutable_places_changed()) {
        place.set_version(new_version);
        place.set_map_id(std::string(map_id));
        const std::string name =
            place.words().empty() ? std::string() : place.words(0).text();
        RETURN_IF_ERROR(Upsert("places", place.id(), map_id,
                               place.SerializeAsString(), name, place.kind(),
                               "", ""));
      }
      for (v1::Connection& connection : *delta.mutable_connections_changed()) {
        connection.set_version(new_version);
        RETURN_IF_ERROR(Upsert("connections", connection.id(), map_id,
                               connection.SerializeAsString(), "", 0,
                               connection.place_a(), connection.place_b()));
      }
      for (v1::ObjectInstance& object : *delta.mutable_objects_changed()) {
        object.set_version(new_version);
        object.set_map_id(std::string(map_id));
        RETURN_IF_ERROR(Upsert("objects", object.id(), map_id,
                               object.SerializeAsString(), object.name(), 0, "",
                               ""));
      }
      for (const std::string& id : delta.objects_removed()) {
        RETURN_IF_ERROR(Remove("objects", id, map_id));
      }
      for (const std::string& id : delta.connections_removed()) {
        RETURN_IF_ERROR(Remove("connections", id, map_id));
      }
      for (const std::string& id : delta.places_removed()) {
        RETURN_IF_ERROR(Remove("places", id, map_id));
      }
      if (change.gridmap.has_value()) {
        ASSIGN_OR_RETURN(
            Statement put,
            db_->Prepare("INSERT INTO gridmaps (map_id, info, yaml, data) "
                         "VALUES (?1, ?2, ?3, ?4) ON CONFLICT(map_id) DO UPDATE "
                         "SET info = excluded.info, yaml = excluded.yaml, "
                         "data = excluded.data"));
        put.Bind(1, map_id)
            .BindBlob(2, change.gridmap->info.SerializeAsString())
            .Bind(3, change.gridmap->yaml)
            .BindBlob(4, change.gridmap->data);
        RETURN_IF_ERROR(put.Run());
        delta.set_gridmap_changed(true);
      }
      if (change.topology.has_value()) {
        ASSIGN_OR_RETURN(
            Statement put,
            db_->Prepare("INSERT INTO topologies (map_id, data) VALUES (?1, ?2) "
                         "ON CONFLICT(map_id) DO UPDATE SET data = excluded.data"));
        put.Bind(1, map_id).BindBlob(2, change.topology->SerializeAsString());
        RETURN_IF_ERROR(put.Run());
        delta.set_topology_changed(true);
      }
      if (change.told.has_value()) {
        RETURN_IF_ERROR(WriteDescription(map_id, *change.told));
      }
      ASSIGN_OR_RETURN(
          Statement history,
          db_->Prepare("INSERT INTO changes (map_id, version, cause, time_ns, "
                       "delta, undo) VALUES (?1, ?2, ?3, ?4, ?5, ?6)"));
      history.Bind(1, map_id)
          .Bind(2, new_version)
          .Bind(3, delta.cause())
          .Bind(4, now)
          .BindBlob(5, delta.SerializeAsString());
      if (change.undo.has_value()) {
        history.BindBlob(6, change.undo->SerializeAsString());
      } else {
        history.BindNull(6);
      }
      RETURN_IF_ERROR(history.Run());
      ASSIGN_OR_RETURN(
          Statement bump,
          db_->Prepare("UPDATE maps SET version = ?2, updated_ns = ?3 WHERE id = ?1"));
      bump.Bind(1, map_id).Bind(2, new_version).Bind(3, now);
      return bump.Run();
    }));
    return std::move(change.delta);
  }

  absl::StatusOr<std::vector<ChangeRecord>> ListChanges(
      absl::string_view map_id, int64_t after_version, int limit) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(
        Statement select,
        db_->Prepare("SELECT delta, undo FROM changes WHERE map_id = ?1 AND "
                     "version > ?2 ORDER BY version LIMIT ?3"));
    select.Bind(1, map_id).Bind(2, after_version).Bind(3, int64_t{limit});
    std::vector<ChangeRecord> records;
    while (true) {
      ASSIGN_OR_RETURN(bool row, select.Step());
      if (!row) break;
      ChangeRecord record;
      ASSIGN_OR_RETURN(record.delta,
                       ParseBlob<v1::MapDelta>(select.ColumnBlob(0), "change"));
      if (!select.ColumnIsNull(1)) {
        ASSIGN_OR_RETURN(record.undo,
                         ParseBlob<v1::MapDelta>(select.ColumnBlob(1), "undo"));
      }
      records.push_back(std::move(record));
    }
    return records;
  }

  absl::Status TrimChanges(absl::string_view map_id,
                           int64_t up_to_version) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(
        Statement remove,
        db_->Prepare("DELETE FROM changes WHERE map_id = ?1 AND version <= ?2"));
    remove.Bind(1, map_id).Bind(2, up_to_version);
    return remove.Run();
  }

  absl::StatusOr<GridmapBlob> LoadGridmap(absl::string_view map_id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    RETURN_IF_ERROR(ReadMapVersion(map_id).status());
    ASSIGN_OR_RETURN(
        Statement select,
        db_->Prepare("SELECT info, yaml, data FROM gridmaps WHERE map_id = ?1"));
    select.Bind(1, map_id);
    ASSIGN_OR_RETURN(bool row, select.Step());
    if (!row) {
      return absl::NotFoundError(
          absl::StrCat("map ", map_id, " has no gridmap yet"));
    }
    GridmapBlob blob;
    ASSIGN_OR_RETURN(blob.info, ParseBlob<v1::GridmapInfo>(select.ColumnBlob(0),
                                                           "gridmap info"));
    blob.yaml = select.ColumnText(1);
    blob.data = select.ColumnBlob(2);
    return blob;
  }

  absl::StatusOr<std::vector<v1::StoredDescription>> ListDescriptions(
      absl::string_view map_id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    RETURN_IF_ERROR(ReadMapVersion(map_id).status());
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare("SELECT data FROM descriptions WHERE map_id = ?1 "
                                  "ORDER BY created_ns, id"));
    select.Bind(1, map_id);
    std::vector<v1::StoredDescription> told;
    while (true) {
      ASSIGN_OR_RETURN(bool row, select.Step());
      if (!row) break;
      ASSIGN_OR_RETURN(v1::StoredDescription one,
                       ParseBlob<v1::StoredDescription>(select.ColumnBlob(0),
                                                        "description"));
      told.push_back(std::move(one));
    }
    return told;
  }

  absl::Status PutDescription(absl::string_view map_id,
                              const v1::StoredDescription& told) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InTransaction([&]() -> absl::Status {
      RETURN_IF_ERROR(ReadMapVersion(map_id).status());
      return WriteDescription(map_id, told);
    });
  }

  absl::Status CreateRobot(const v1::Robot& robot) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InTransaction([&]() -> absl::Status {
      ASSIGN_OR_RETURN(Statement exists,
                       db_->Prepare("SELECT id FROM robots WHERE id = ?1 OR name = ?2"));
      exists.Bind(1, robot.id()).Bind(2, robot.name());
      ASSIGN_OR_RETURN(bool taken, exists.Step());
      if (taken) {
        return absl::AlreadyExistsError(
            absl::StrCat("a robot named '", robot.name(), "' already exists"));
      }
      ASSIGN_OR_RETURN(Statement insert,
                       db_->Prepare("INSERT INTO robots (id, name, data) VALUES "
                                    "(?1, ?2, ?3)"));
      insert.Bind(1, robot.id())
          .Bind(2, robot.name())
          .BindBlob(3, robot.SerializeAsString());
      return insert.Run();
    });
  }

  absl::StatusOr<std::vector<v1::Robot>> ListRobots() override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare("SELECT data FROM robots ORDER BY name"));
    return ReadAll<v1::Robot>(select, "robot");
  }

  absl::StatusOr<std::vector<v1::RobotPose>> ListLastPoses() override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare("SELECT data FROM robot_poses ORDER BY robot_id, map_id"));
    return ReadAll<v1::RobotPose>(select, "pose");
  }

  absl::Status RecordPose(const PoseRecord& record) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const v1::RobotPose& pose = record.pose;
    return InTransaction([&]() -> absl::Status {
      ASSIGN_OR_RETURN(
          Statement put,
          db_->Prepare("INSERT INTO robot_poses (robot_id, map_id, sequence, "
                       "place_id, data) VALUES (?1, ?2, ?3, ?4, ?5) "
                       "ON CONFLICT(robot_id, map_id) DO UPDATE SET sequence = "
                       "excluded.sequence, place_id = excluded.place_id, data = "
                       "excluded.data"));
      put.Bind(1, pose.robot_id())
          .Bind(2, pose.map_id())
          .Bind(3, pose.sequence())
          .Bind(4, pose.place_id())
          .BindBlob(5, pose.SerializeAsString());
      absl::Status status = put.Run();
      if (absl::IsFailedPrecondition(status)) {
        return absl::NotFoundError(absl::StrCat("unknown robot ", pose.robot_id(),
                                                " or map ", pose.map_id()));
      }
      RETURN_IF_ERROR(status);
      if (record.close_visit_at.has_value()) {
        ASSIGN_OR_RETURN(
            Statement close,
            db_->Prepare("UPDATE visits SET left_ns = ?3 WHERE robot_id = ?1 AND "
                         "map_id = ?2 AND left_ns IS NULL"));
        close.Bind(1, pose.robot_id()).Bind(2, pose.map_id()).Bind(3, *record.close_visit_at);
        RETURN_IF_ERROR(close.Run());
      }
      if (record.open_visit.has_value()) {
        const v1::Visit& visit = *record.open_visit;
        ASSIGN_OR_RETURN(
            Statement open,
            db_->Prepare("INSERT INTO visits (robot_id, map_id, place_id, "
                         "entered_ns) VALUES (?1, ?2, ?3, ?4)"));
        open.Bind(1, visit.robot_id())
            .Bind(2, visit.map_id())
            .Bind(3, visit.place_id())
            .Bind(4, TimestampToNanos(visit.entered()));
        RETURN_IF_ERROR(open.Run());
      }
      return absl::OkStatus();
    });
  }

  absl::StatusOr<std::vector<v1::Visit>> ListVisits(absl::string_view robot_id,
                                                    absl::string_view map_id,
                                                    int64_t since_nanos,
                                                    int limit) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(
        Statement select,
        db_->Prepare("SELECT place_id, entered_ns, left_ns FROM visits WHERE "
                     "robot_id = ?1 AND map_id = ?2 AND (left_ns IS NULL OR "
                     "left_ns >= ?3) ORDER BY entered_ns DESC, id DESC LIMIT ?4"));
    select.Bind(1, robot_id)
        .Bind(2, map_id)
        .Bind(3, since_nanos)
        .Bind(4, int64_t{limit > 0 ? limit : -1});
    std::vector<v1::Visit> visits;
    while (true) {
      ASSIGN_OR_RETURN(bool row, select.Step());
      if (!row) break;
      v1::Visit visit;
      visit.set_robot_id(std::string(robot_id));
      visit.set_map_id(std::string(map_id));
      visit.set_place_id(select.ColumnText(0));
      *visit.mutable_entered() = NanosToTimestamp(select.ColumnInt(1));
      if (!select.ColumnIsNull(2)) {
        *visit.mutable_left() = NanosToTimestamp(select.ColumnInt(2));
      }
      visits.push_back(std::move(visit));
    }
    return visits;
  }

  absl::Status PruneVisits(int64_t before_nanos) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(Statement remove,
                     db_->Prepare("DELETE FROM visits WHERE left_ns IS NOT NULL "
                                  "AND left_ns < ?1"));
    remove.Bind(1, before_nanos);
    return remove.Run();
  }

  absl::Status PutDictionaryEntry(const v1::GenericObject& entry) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(
        Statement put,
        db_->Prepare("INSERT INTO dictionary (type, data) VALUES (?1, ?2) "
                     "ON CONFLICT(type) DO UPDATE SET data = excluded.data"));
    put.Bind(1, entry.type()).BindBlob(2, entry.SerializeAsString());
    return put.Run();
  }

  absl::StatusOr<std::vector<v1::GenericObject>> ListDictionary() override {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare("SELECT data FROM dictionary ORDER BY type"));
    return ReadAll<v1::GenericObject>(select, "dictionary entry");
  }

  absl::Status AddSignature(absl::string_view map_id,
                            const v1::VisualSignature& signature) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InTransaction([&]() -> absl::Status {
      RETURN_IF_ERROR(ReadMapVersion(map_id).status());
      v1::VisualSignature without_image = signature;
      without_image.clear_image();
      ASSIGN_OR_RETURN(
          Statement insert,
          db_->Prepare("INSERT INTO signatures (id, map_id, place_id, created_ns, "
                       "data, image) VALUES (?1, ?2, ?3, ?4, ?5, ?6)"));
      insert.Bind(1, signature.id())
          .Bind(2, map_id)
          .Bind(3, signature.place_id())
          .Bind(4, TimestampToNanos(signature.taken()))
          .BindBlob(5, without_image.SerializeAsString());
      if (signature.has_image()) insert.BindBlob(6, signature.image());
      else insert.BindNull(6);
      return insert.Run();
    });
  }

  absl::StatusOr<std::vector<v1::VisualSignature>> ListSignatures(
      absl::string_view map_id, bool with_images) override {
    std::lock_guard<std::mutex> lock(mutex_);
    RETURN_IF_ERROR(ReadMapVersion(map_id).status());
    ASSIGN_OR_RETURN(
        Statement select,
        db_->Prepare(with_images
                         ? "SELECT data, image FROM signatures WHERE map_id = ?1 "
                           "ORDER BY created_ns, id"
                         : "SELECT data FROM signatures WHERE map_id = ?1 ORDER "
                           "BY created_ns, id"));
    select.Bind(1, map_id);
    std::vector<v1::VisualSignature> signatures;
    while (true) {
      ASSIGN_OR_RETURN(bool row, select.Step());
      if (!row) break;
      ASSIGN_OR_RETURN(v1::VisualSignature signature,
                       ParseBlob<v1::VisualSignature>(select.ColumnBlob(0),
                                                      "signature"));
      if (with_images && !select.ColumnIsNull(1)) {
        signature.set_image(select.ColumnBlob(1));
      }
      signatures.push_back(std::move(signature));
    }
    return signatures;
  }

  absl::Status PutClassifier(absl::string_view map_id,
                             const v1::ClassifierInfo& info,
                             absl::string_view model) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InTransaction([&]() -> absl::Status {
      RETURN_IF_ERROR(ReadMapVersion(map_id).status());
      ASSIGN_OR_RETURN(
          Statement put,
          db_->Prepare("INSERT INTO classifiers (map_id, info, model) VALUES "
                       "(?1, ?2, ?3) ON CONFLICT(map_id) DO UPDATE SET info = "
                       "excluded.info, model = excluded.model"));
      put.Bind(1, map_id).BindBlob(2, info.SerializeAsString()).BindBlob(3, model);
      return put.Run();
    });
  }

  absl::StatusOr<std::pair<v1::ClassifierInfo, std::string>> LoadClassifier(
      absl::string_view map_id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    RETURN_IF_ERROR(ReadMapVersion(map_id).status());
    ASSIGN_OR_RETURN(
        Statement select,
        db_->Prepare("SELECT info, model FROM classifiers WHERE map_id = ?1"));
    select.Bind(1, map_id);
    ASSIGN_OR_RETURN(bool row, select.Step());
    if (!row) {
      return absl::NotFoundError(
          absl::StrCat("map ", map_id, " has no trained classifier"));
    }
    ASSIGN_OR_RETURN(v1::ClassifierInfo info,
                     ParseBlob<v1::ClassifierInfo>(select.ColumnBlob(0),
                                                   "classifier info"));
    return std::make_pair(std::move(info), select.ColumnBlob(1));
  }

 private:
  // REQUIRES: mutex_ held. Runs `body` inside BEGIN IMMEDIATE ... COMMIT,
  // rolling back when it fails.
  template <typename Body>
  absl::Status InTransaction(Body body) {
    RETURN_IF_ERROR(db_->Exec("BEGIN IMMEDIATE"));
    absl::Status status = body();
    if (status.ok()) status = db_->Exec("COMMIT");
    if (!status.ok()) db_->Exec("ROLLBACK").IgnoreError();
    return status;
  }

  // REQUIRES: mutex_ held.
  absl::StatusOr<int64_t> ReadMapVersion(absl::string_view map_id) {
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare("SELECT version FROM maps WHERE id = ?1"));
    select.Bind(1, map_id);
    ASSIGN_OR_RETURN(bool row, select.Step());
    if (!row) return absl::NotFoundError(absl::StrCat("unknown map ", map_id));
    return select.ColumnInt(0);
  }

  // REQUIRES: mutex_ held.
  absl::StatusOr<v1::MapInfo> ReadMapInfo(absl::string_view map_id) {
    ASSIGN_OR_RETURN(
        Statement select,
        db_->Prepare("SELECT id, name, description, version, created_ns, "
                     "updated_ns, (SELECT info FROM gridmaps WHERE map_id = "
                     "maps.id), EXISTS (SELECT 1 FROM topologies WHERE map_id = "
                     "maps.id) FROM maps WHERE id = ?1"));
    select.Bind(1, map_id);
    ASSIGN_OR_RETURN(bool row, select.Step());
    if (!row) return absl::NotFoundError(absl::StrCat("unknown map ", map_id));
    v1::MapInfo info;
    info.set_id(select.ColumnText(0));
    info.set_name(select.ColumnText(1));
    info.set_description(select.ColumnText(2));
    info.set_version(select.ColumnInt(3));
    *info.mutable_created() = NanosToTimestamp(select.ColumnInt(4));
    *info.mutable_updated() = NanosToTimestamp(select.ColumnInt(5));
    if (!select.ColumnIsNull(6)) {
      ASSIGN_OR_RETURN(*info.mutable_gridmap(),
                       ParseBlob<v1::GridmapInfo>(select.ColumnBlob(6),
                                                  "gridmap info"));
    }
    info.set_has_topology(select.ColumnInt(7) != 0);
    return info;
  }

  // REQUIRES: mutex_ held.
  template <typename Message>
  absl::Status ReadEntities(const char* table, absl::string_view map_id,
                            std::vector<Message>* out) {
    ASSIGN_OR_RETURN(Statement select,
                     db_->Prepare(absl::StrCat("SELECT data FROM ", table,
                                               " WHERE map_id = ?1 ORDER BY id")));
    select.Bind(1, map_id);
    ASSIGN_OR_RETURN(*out, ReadAll<Message>(select, table));
    return absl::OkStatus();
  }

  template <typename Message>
  absl::StatusOr<std::vector<Message>> ReadAll(Statement& select,
                                               const char* what) {
    std::vector<Message> out;
    while (true) {
      ASSIGN_OR_RETURN(bool row, select.Step());
      if (!row) break;
      ASSIGN_OR_RETURN(Message message,
                       ParseBlob<Message>(select.ColumnBlob(0), what));
      out.push_back(std::move(message));
    }
    return out;
  }

  // REQUIRES: mutex_ held, inside a transaction. Inserts or updates one
  // entity row of `map_id`; an id that belongs to another map is refused.
  absl::Status Upsert(const char* table, const std::string& id,
                      absl::string_view map_id, const std::string& data,
                      const std::string& name, int kind,
                      const std::string& place_a, const std::string& place_b) {
    if (id.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("a row of ", table,
                                                     " has no id"));
    }
    std::string sql;
    if (absl::string_view(table) == "connections") {
      sql = "INSERT INTO connections (id, map_id, place_a, place_b, data) VALUES "
            "(?1, ?2, ?6, ?7, ?3) ON CONFLICT(id) DO UPDATE SET place_a = "
            "excluded.place_a, place_b = excluded.place_b, data = excluded.data "
            "WHERE connections.map_id = excluded.map_id";
    } else {
      sql = absl::StrCat("INSERT INTO ", table,
                         " (id, map_id, data, name, kind) VALUES (?1, ?2, ?3, "
                         "?4, ?5) ON CONFLICT(id) DO UPDATE SET data = "
                         "excluded.data, name = excluded.name, kind = "
                         "excluded.kind WHERE ",
                         table, ".map_id = excluded.map_id");
    }
    ASSIGN_OR_RETURN(Statement put, db_->Prepare(sql));
    put.Bind(1, id).Bind(2, map_id).BindBlob(3, data);
    if (absl::string_view(table) == "connections") {
      put.Bind(6, place_a).Bind(7, place_b);
    } else {
      put.Bind(4, name).Bind(5, int64_t{kind});
    }
    absl::Status status = put.Run();
    if (absl::IsFailedPrecondition(status)) {
      return absl::FailedPreconditionError(absl::StrCat(
          "cannot write ", id, " to ", table, ": it refers to a missing row"));
    }
    RETURN_IF_ERROR(status);
    if (db_->Changes() != 1) {
      return absl::FailedPreconditionError(
          absl::StrCat(id, " belongs to another map"));
    }
    return absl::OkStatus();
  }

  // REQUIRES: mutex_ held, inside a transaction.
  absl::Status Remove(const char* table, const std::string& id,
                      absl::string_view map_id) {
    ASSIGN_OR_RETURN(Statement remove,
                     db_->Prepare(absl::StrCat("DELETE FROM ", table,
                                               " WHERE id = ?1 AND map_id = ?2")));
    remove.Bind(1, id).Bind(2, map_id);
    absl::Status status = remove.Run();
    if (absl::IsFailedPrecondition(status)) {
      return absl::FailedPreconditionError(
          absl::StrCat("cannot remove ", id, ": other rows still refer to it"));
    }
    RETURN_IF_ERROR(status);
    if (db_->Changes() != 1) {
      return absl::FailedPreconditionError(
          absl::StrCat("cannot remove ", id, " from ", table, ": not on this map"));
    }
    return absl::OkStatus();
  }

  // REQUIRES: mutex_ held, inside a transaction.
  absl::Status WriteDescription(absl::string_view map_id,
                                const v1::StoredDescription& told) {
    ASSIGN_OR_RETURN(
        Statement put,
        db_->Prepare("INSERT INTO descriptions (id, map_id, created_ns, data) "
                     "VALUES (?1, ?2, ?3, ?4) ON CONFLICT(id) DO UPDATE SET "
                     "data = excluded.data"));
    put.Bind(1, told.id())
        .Bind(2, map_id)
        .Bind(3, NowNanos())
        .BindBlob(4, told.SerializeAsString());
    return put.Run();
  }

  std::mutex mutex_;
  std::unique_ptr<Database> db_;  // GUARDED_BY(mutex_)
};

}  // namespace

int CurrentSchemaVersion() { return sqlite::LatestSchemaVersion(); }

absl::StatusOr<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path) {
  ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path));
  // WAL lets readers run beside the writer; NORMAL sync is durable across
  // process crashes and only risks the last commits on power loss.
  RETURN_IF_ERROR(db->Exec("PRAGMA busy_timeout = 5000"));
  {
    ASSIGN_OR_RETURN(Statement wal, db->Prepare("PRAGMA journal_mode = WAL"));
    RETURN_IF_ERROR(wal.Step().status());
  }
  RETURN_IF_ERROR(db->Exec("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON"));
  RETURN_IF_ERROR(sqlite::Migrate(*db));
  return std::unique_ptr<Store>(new SqliteStore(std::move(db)));
}

}  // namespace hyselam::storage
