// Schema migrations of the SQLite store.
#ifndef HYSELAM_STORAGE_SQLITE_MIGRATIONS_H_
#define HYSELAM_STORAGE_SQLITE_MIGRATIONS_H_

#include "absl/status/status.h"
#include "storage/sqlite/sqlite_db.h"

namespace hyselam::storage::sqlite {

int LatestSchemaVersion();

// Brings the database to LatestSchemaVersion(), one transaction per step.
// FAILED_PRECONDITION when the database's schema is newer than this build's.
absl::Status Migrate(Database& db);

}  // namespace hyselam::storage::sqlite

#endif  // HYSELAM_STORAGE_SQLITE_MIGRATIONS_H_
