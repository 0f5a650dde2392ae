// A Store that fails on purpose, as LevelDB's fault-injection environment
// does for files: it forwards every call to a real store, and a write can
// be made to fail with the errors the SQLite store gives (UNAVAILABLE for a
// busy database, RESOURCE_EXHAUSTED for a full disk) without reaching it.
//
// Thread-safety: the fault settings are atomic; the rest is the wrapped
// store's.
#ifndef HYSELAM_TESTS_TESTING_FAULTY_STORE_H_
#define HYSELAM_TESTS_TESTING_FAULTY_STORE_H_

#include <atomic>
#include <memory>

#include "storage/store.h"

namespace hyselam::testing {

enum class Fault {
  kNone,
  kBusy,      // SQLITE_BUSY: another writer holds the database
  kDiskFull,  // SQLITE_FULL
};

class FaultyStore : public storage::Store {
 public:
  explicit FaultyStore(std::unique_ptr<storage::Store> store)
      : store_(std::move(store)) {}

  // The `n`th write from now (1: the next) fails with `fault`; the others
  // go through.
  void FailWrite(int n, Fault fault);
  // Every write fails with `fault` until Heal() (a disk that filled up).
  void FailAllWrites(Fault fault);
  void Heal();
  // Writes attempted since the store was made (failed ones included).
  int64_t writes() const { return writes_.load(); }

  absl::Status CreateMap(const v1::MapInfo& info) override;
  absl::StatusOr<std::vector<v1::MapInfo>> ListMaps() override {
    return store_->ListMaps();
  }
  absl::StatusOr<storage::MapContents> LoadMap(
      absl::string_view map_id) override {
    return store_->LoadMap(map_id);
  }
  absl::Status DeleteMap(absl::string_view map_id) override;
  absl::StatusOr<v1::MapDelta> CommitMapChange(
      absl::string_view map_id, storage::MapChange change) override;
  absl::StatusOr<std::vector<storage::ChangeRecord>> ListChanges(
      absl::string_view map_id, int64_t after_version, int limit) override {
    return store_->ListChanges(map_id, after_version, limit);
  }
  absl::Status TrimChanges(absl::string_view map_id,
                           int64_t up_to_version) override;
  absl::StatusOr<storage::GridmapBlob> LoadGridmap(
      absl::string_view map_id) override {
    return store_->LoadGridmap(map_id);
  }
  absl::StatusOr<std::vector<v1::StoredDescription>> ListDescriptions(
      absl::string_view map_id) override {
    return store_->ListDescriptions(map_id);
  }
  absl::Status PutDescription(absl::string_view map_id,
                              const v1::StoredDescription& told) override;
  absl::Status CreateRobot(const v1::Robot& robot) override;
  absl::StatusOr<std::vector<v1::Robot>> ListRobots() override {
    return store_->ListRobots();
  }
  absl::StatusOr<std::vector<v1::RobotPose>> ListLastPoses() override {
    return store_->ListLastPoses();
  }
  absl::Status RecordPose(const storage::PoseRecord& record) override;
  absl::StatusOr<std::vector<v1::Visit>> ListVisits(absl::string_view robot_id,
                                                    absl::string_view map_id,
                                                    int64_t since_nanos,
                                                    int limit) override {
    return store_->ListVisits(robot_id, map_id, since_nanos, limit);
  }
  absl::Status PruneVisits(int64_t before_nanos) override;
  absl::Status PutDictionaryEntry(const v1::GenericObject& entry) override;
  absl::StatusOr<std::vector<v1::GenericObject>> ListDictionary() override {
    return store_->ListDictionary();
  }
  absl::Status AddSignature(absl::string_view map_id,
                            const v1::VisualSignature& signature) override;
  absl::StatusOr<std::vector<v1::VisualSignature>> ListSignatures(
      absl::string_view map_id, bool with_images) override {
    return store_->ListSignatures(map_id, with_images);
  }
  absl::Status PutClassifier(absl::string_view map_id,
                             const v1::ClassifierInfo& info,
                             absl::string_view model) override;
  absl::StatusOr<std::pair<v1::ClassifierInfo, std::string>> LoadClassifier(
      absl::string_view map_id) override {
    return store_->LoadClassifier(map_id);
  }

 private:
  // Counts a write and says whether it fails, and how.
  absl::Status Admit(const char* operation);

  std::unique_ptr<storage::Store> store_;
  std::atomic<int64_t> writes_{0};
  std::atomic<int64_t> fail_at_{0};  // the write number that fails; 0: none
  std::atomic<Fault> one_fault_{Fault::kNone};
  std::atomic<Fault> all_fault_{Fault::kNone};
};

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_FAULTY_STORE_H_
