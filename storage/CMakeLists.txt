add_library(hyselam_storage STATIC
  sqlite/migrations.cc
  sqlite/sqlite_db.cc
  sqlite/sqlite_store.cc
)
target_link_libraries(hyselam_storage PUBLIC
  hyselam_proto hyselam_common SQLite::SQLite3 absl::status absl::statusor)
