// The SQLite backend: the conformance suite, plus what is SQLite's own
// (pragmas, schema versions).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/store.h"
#include "tests/store_suite.h"

namespace hyselam::testing {
namespace {

std::unique_ptr<storage::Store> OpenSqlite(const TempDir& dir,
                                           const std::string& name) {
  auto store = storage::OpenSqliteStore(dir.File(name + ".db"));
  if (!store.ok()) {
    ADD_FAILURE() << store.status();
    return nullptr;
  }
  return std::move(*store);
}

INSTANTIATE_TEST_SUITE_P(Sqlite, StoreSuite,
                         ::testing::Values(StoreBackend{"sqlite", OpenSqlite}),
                         [](const auto& info) { return info.param.name; });

std::string Pragma(const std::string& path, const std::string& name) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, ("PRAGMA " + name).c_str(), -1, &stmt, nullptr);
  std::string value;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    value = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

TEST(SqliteStoreTest, DatabaseIsInWalModeAtTheCurrentSchemaVersion) {
  TempDir dir;
  const std::string path = dir.File("a.db");
  ASSERT_TRUE(storage::OpenSqliteStore(path).ok());
  EXPECT_EQ(Pragma(path, "journal_mode"), "wal");
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, "SELECT version FROM schema_version", -1, &stmt,
                     nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(stmt, 0), storage::CurrentSchemaVersion());
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

// A database at `path` holding one map, "office".
void WriteOneMap(const std::string& path) {
  auto store = storage::OpenSqliteStore(path);
  ASSERT_TRUE(store.ok()) << store.status();
  v1::MapInfo info;
  info.set_id("map_1");
  info.set_name("office");
  ASSERT_TRUE((*store)->CreateMap(info).ok());
}

TEST(SqliteStoreTest, ReopeningMigratesNothingAndKeepsData) {
  TempDir dir;
  const std::string path = dir.File("a.db");
  ASSERT_NO_FATAL_FAILURE(WriteOneMap(path));
  auto store = storage::OpenSqliteStore(path);
  ASSERT_TRUE(store.ok()) << store.status();
  auto maps = (*store)->ListMaps();
  ASSERT_TRUE(maps.ok());
  EXPECT_EQ(maps->size(), 1u);
}

TEST(SqliteStoreTest, DatabaseFromANewerServerIsRefusedClearly) {
  TempDir dir;
  const std::string path = dir.File("a.db");
  ASSERT_TRUE(storage::OpenSqliteStore(path).ok());
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "UPDATE schema_version SET version = 999", nullptr, nullptr,
               nullptr);
  sqlite3_close(db);
  auto store = storage::OpenSqliteStore(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(store.status().message()),
              ::testing::HasSubstr("newer"));
}

// Every query plan of `sql` on the database at `path`, joined.
std::string QueryPlan(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, ("EXPLAIN QUERY PLAN " + sql).c_str(), -1, &stmt,
                     nullptr);
  std::string plan;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    plan += reinterpret_cast<const char*>(sqlite3_column_text(stmt, 3));
    plan += "; ";
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return plan;
}

// The statement RecordPose runs when a robot leaves a place (as in
// sqlite_store.cc, with values).
constexpr char kCloseOpenVisit[] =
    "UPDATE visits SET left_ns = 1 WHERE robot_id = 'r' AND map_id = 'm' AND "
    "left_ns IS NULL";

TEST(SqliteStoreTest, ClosingARobotsVisitUsesTheOpenVisitIndex) {
  TempDir dir;
  const std::string path = dir.File("a.db");
  ASSERT_TRUE(storage::OpenSqliteStore(path).ok());
  // The statement RecordPose runs when a robot leaves a place: without the
  // partial index it scanned every visit the robot ever made on the map.
  EXPECT_THAT(QueryPlan(path, kCloseOpenVisit),
              ::testing::HasSubstr("visits_open"));
}

TEST(SqliteStoreTest, ADatabaseAtSchemaOneIsMigratedKeepingItsData) {
  TempDir dir;
  const std::string path = dir.File("a.db");
  ASSERT_NO_FATAL_FAILURE(WriteOneMap(path));
  // Back to what a server of schema 1 left.
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  ASSERT_EQ(
      sqlite3_exec(
          db, "DROP INDEX visits_open; UPDATE schema_version SET version = 1",
          nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  auto store = storage::OpenSqliteStore(path);
  ASSERT_TRUE(store.ok()) << store.status();
  auto maps = (*store)->ListMaps();
  ASSERT_TRUE(maps.ok());
  EXPECT_EQ(maps->size(), 1u);
  EXPECT_THAT(QueryPlan(path, kCloseOpenVisit),
              ::testing::HasSubstr("visits_open"));
}

TEST(SqliteStoreTest, NotADatabaseIsAnError) {
  TempDir dir;
  const std::string path = dir.File("a.db");
  FILE* file = std::fopen(path.c_str(), "w");
  std::fputs(
      "this is not a database, just text that is long enough to matter......",
      file);
  std::fclose(file);
  auto store = storage::OpenSqliteStore(path);
  EXPECT_FALSE(store.ok());
}

}  // namespace
}  // namespace hyselam::testing
