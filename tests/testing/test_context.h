// A server context on a temporary SQLite database, for handler tests. The
// store is wrapped in a FaultyStore (faults()), which passes everything
// through until a test injects a failure.
#ifndef HYSELAM_TESTS_TESTING_TEST_CONTEXT_H_
#define HYSELAM_TESTS_TESTING_TEST_CONTEXT_H_

#include <memory>

#include "server/core/server_context.h"
#include "tests/testing/faulty_store.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {

class TestContext {
 public:
  TestContext();
  ~TestContext();
  core::ServerContext& context() { return context_; }
  core::ServerContext* operator->() { return &context_; }
  const TempDir& dir() const { return dir_; }
  // The store under the registries, for tests that inject faults or look
  // at what was written.
  FaultyStore& faults() { return *store_; }

  // Closes and reopens everything on the same database, as a restart would.
  void Restart();

 private:
  void Open();

  TempDir dir_;
  std::unique_ptr<FaultyStore> store_;
  std::unique_ptr<core::MapRegistry> maps_;
  std::unique_ptr<core::RobotRegistry> robots_;
  std::unique_ptr<core::EventHub> events_;
  std::unique_ptr<core::LocalizationRegistry> localization_;
  std::unique_ptr<core::ObjectDictionary> dictionary_;
  core::ServerContext context_;
};

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_TEST_CONTEXT_H_
