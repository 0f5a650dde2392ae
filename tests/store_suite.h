// The store conformance suite: every Store backend must pass it. A backend's
// test instantiates it with a way to open a store at a location:
//
//   INSTANTIATE_TEST_SUITE_P(Sqlite, StoreSuite,
//                            ::testing::Values(StoreBackend{"sqlite", ...}));
#ifndef HYSELAM_TESTS_STORE_SUITE_H_
#define HYSELAM_TESTS_STORE_SUITE_H_

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "storage/store.h"
#include "tests/testing/temp_dir.h"

namespace hyselam::testing {

struct StoreBackend {
  std::string name;
  // Opens (creating when new) the store at a location under `dir`; the same
  // location reopens the same data.
  std::function<std::unique_ptr<storage::Store>(const TempDir& dir, const std::string& name)>
      open;
};

inline void PrintTo(const StoreBackend& backend, std::ostream* out) { *out << backend.name; }

class StoreSuite : public ::testing::TestWithParam<StoreBackend> {
 protected:
  void SetUp() override;
  void Reopen();

  TempDir dir_;
  std::unique_ptr<storage::Store> store_;
};

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_STORE_SUITE_H_
