// A thin RAII layer over the SQLite C API: a connection and prepared
// statements that report errors as absl::Status.
//
// Not thread-safe: the owner serialises access.
#ifndef HYSELAM_STORAGE_SQLITE_SQLITE_DB_H_
#define HYSELAM_STORAGE_SQLITE_SQLITE_DB_H_

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace hyselam::storage::sqlite {

class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  Statement(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite.
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, absl::string_view text);
  Statement& BindBlob(int index, absl::string_view bytes);
  Statement& BindNull(int index);

  // Steps once: true with a row, false when done.
  absl::StatusOr<bool> Step();
  // Steps to completion, for statements without rows.
  absl::Status Run();
  // Rewinds for another execution with new bindings.
  void Reset();

  int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;
  std::string ColumnBlob(int column) const;
  bool ColumnIsNull(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
};

class Database {
 public:
  // Opens or creates the database file.
  static absl::StatusOr<std::unique_ptr<Database>> Open(const std::string& path);
  ~Database();

  // Runs one or more statements without results.
  absl::Status Exec(absl::string_view sql);
  absl::StatusOr<Statement> Prepare(absl::string_view sql);
  int64_t Changes() const;

  // Turns the last SQLite error into a status, with `context` first.
  absl::Status Error(absl::string_view context) const;

  sqlite3* raw() { return db_; }

 private:
  explicit Database(sqlite3* db) : db_(db) {}
  sqlite3* db_;
};

// Maps a SQLite result code to the closest absl status code.
absl::Status SqliteStatus(int code, absl::string_view message);

}  // namespace hyselam::storage::sqlite

#endif  // HYSELAM_STORAGE_SQLITE_SQLITE_DB_H_
