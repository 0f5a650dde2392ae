#include "storage/sqlite/migrations.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "server/common/status_macros.h"

namespace hyselam::storage::sqlite {
namespace {

// Step i takes the schema from version i to i + 1. Never edit a released
// step: append a new one.
const std::vector<const char*>& Steps() {
  static const std::vector<const char*> steps = {
      // 0 -> 1: the whole semantic map.
      R"sql(
CREATE TABLE maps (
  id TEXT PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL DEFAULT '',
  version INTEGER NOT NULL,
  created_ns INTEGER NOT NULL,
  updated_ns INTEGER NOT NULL
);
CREATE TABLE gridmaps (
  map_id TEXT PRIMARY KEY REFERENCES maps(id),
  info BLOB NOT NULL,
  yaml TEXT NOT NULL DEFAULT '',
  data BLOB NOT NULL
);
CREATE TABLE topologies (
  map_id TEXT PRIMARY KEY REFERENCES maps(id),
  data BLOB NOT NULL
);
CREATE TABLE places (
  id TEXT PRIMARY KEY,
  map_id TEXT NOT NULL REFERENCES maps(id),
  name TEXT NOT NULL DEFAULT '',
  kind INTEGER NOT NULL DEFAULT 0,
  data BLOB NOT NULL
);
CREATE INDEX places_by_map ON places(map_id);
CREATE TABLE connections (
  id TEXT PRIMARY KEY,
  map_id TEXT NOT NULL REFERENCES maps(id),
  place_a TEXT NOT NULL REFERENCES places(id),
  place_b TEXT NOT NULL REFERENCES places(id),
  data BLOB NOT NULL
);
CREATE INDEX connections_by_map ON connections(map_id);
CREATE INDEX connections_by_a ON connections(place_a);
CREATE INDEX connections_by_b ON connections(place_b);
CREATE TABLE objects (
  id TEXT PRIMARY KEY,
  map_id TEXT NOT NULL REFERENCES maps(id),
  name TEXT NOT NULL DEFAULT '',
  kind INTEGER NOT NULL DEFAULT 0,
  data BLOB NOT NULL
);
CREATE INDEX objects_by_map ON objects(map_id);
CREATE TABLE changes (
  map_id TEXT NOT NULL REFERENCES maps(id),
  version INTEGER NOT NULL,
  cause TEXT NOT NULL,
  time_ns INTEGER NOT NULL,
  delta BLOB NOT NULL,
  undo BLOB,
  PRIMARY KEY (map_id, version)
);
CREATE TABLE descriptions (
  id TEXT PRIMARY KEY,
  map_id TEXT NOT NULL REFERENCES maps(id),
  created_ns INTEGER NOT NULL,
  data BLOB NOT NULL
);
CREATE INDEX descriptions_by_map ON descriptions(map_id);
CREATE TABLE robots (
  id TEXT PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  data BLOB NOT NULL
);
CREATE TABLE robot_poses (
  robot_id TEXT NOT NULL REFERENCES robots(id),
  map_id TEXT NOT NULL REFERENCES maps(id),
  sequence INTEGER NOT NULL,
  place_id TEXT NOT NULL DEFAULT '',
  data BLOB NOT NULL,
  PRIMARY KEY (robot_id, map_id)
);
CREATE TABLE visits (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  robot_id TEXT NOT NULL REFERENCES robots(id),
  map_id TEXT NOT NULL REFERENCES maps(id),
  place_id TEXT NOT NULL,
  entered_ns INTEGER NOT NULL,
  left_ns INTEGER
);
CREATE INDEX visits_by_robot ON visits(robot_id, map_id, entered_ns);
CREATE TABLE dictionary (
  type TEXT PRIMARY KEY,
  data BLOB NOT NULL
);
CREATE TABLE signatures (
  id TEXT PRIMARY KEY,
  map_id TEXT NOT NULL REFERENCES maps(id),
  place_id TEXT NOT NULL,
  created_ns INTEGER NOT NULL,
  data BLOB NOT NULL,
  image BLOB
);
CREATE INDEX signatures_by_map ON signatures(map_id, place_id);
CREATE TABLE classifiers (
  map_id TEXT PRIMARY KEY REFERENCES maps(id),
  info BLOB NOT NULL,
  model BLOB NOT NULL
);
)sql",
      // 1 -> 2: a robot's open visit, found by an index instead of a scan
      // of all its visits (closing it is part of every pose that changes
      // place; the scan grew with every visit until pruned).
      R"sql(
CREATE INDEX visits_open ON visits(robot_id, map_id) WHERE left_ns IS NULL;
)sql",
  };
  return steps;
}

absl::StatusOr<int> ReadVersion(Database& db) {
  RETURN_IF_ERROR(db.Exec(
      "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)"));
  ASSIGN_OR_RETURN(Statement select,
                   db.Prepare("SELECT version FROM schema_version"));
  ASSIGN_OR_RETURN(bool row, select.Step());
  if (!row) {
    RETURN_IF_ERROR(db.Exec("INSERT INTO schema_version (version) VALUES (0)"));
    return 0;
  }
  return static_cast<int>(select.ColumnInt(0));
}

}  // namespace

int LatestSchemaVersion() { return static_cast<int>(Steps().size()); }

absl::Status Migrate(Database& db) {
  RETURN_IF_ERROR(db.Exec("BEGIN IMMEDIATE"));
  absl::StatusOr<int> version = ReadVersion(db);
  if (!version.ok()) {
    db.Exec("ROLLBACK").IgnoreError();
    return version.status();
  }
  RETURN_IF_ERROR(db.Exec("COMMIT"));
  if (*version > LatestSchemaVersion()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the database has schema version ", *version,
        ", newer than this server's ", LatestSchemaVersion(),
        ": it was written by a newer hyselamd; upgrade the server"));
  }
  for (int step = *version; step < LatestSchemaVersion(); ++step) {
    RETURN_IF_ERROR(db.Exec("BEGIN IMMEDIATE"));
    absl::Status status = db.Exec(Steps()[step]);
    if (status.ok()) {
      status = db.Exec(absl::StrCat("UPDATE schema_version SET version = ", step + 1));
    }
    if (status.ok()) status = db.Exec("COMMIT");
    if (!status.ok()) {
      db.Exec("ROLLBACK").IgnoreError();
      return absl::Status(status.code(),
                          absl::StrCat("schema migration to version ", step + 1,
                                       " failed: ", status.message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace hyselam::storage::sqlite
