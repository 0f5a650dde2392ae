#include "tests/testing/faulty_store.h"

#include "absl/strings/str_cat.h"

namespace hyselam::testing {
namespace {

// The messages the SQLite store gives for the same conditions.
absl::Status Error(Fault fault, const char* operation) {
  switch (fault) {
    case Fault::kBusy:
      return absl::UnavailableError(
          absl::StrCat(operation, ": database is locked (injected fault)"));
    case Fault::kDiskFull:
      return absl::ResourceExhaustedError(absl::StrCat(
          operation, ": database or disk is full (injected fault)"));
    case Fault::kNone:
      break;
  }
  return absl::OkStatus();
}

}  // namespace

void FaultyStore::FailWrite(int n, Fault fault) {
  one_fault_ = fault;
  fail_at_ = writes_.load() + n;
}

void FaultyStore::FailAllWrites(Fault fault) { all_fault_ = fault; }

void FaultyStore::Heal() {
  all_fault_ = Fault::kNone;
  fail_at_ = 0;
}

absl::Status FaultyStore::Admit(const char* operation) {
  const int64_t n = ++writes_;
  if (all_fault_.load() != Fault::kNone)
    return Error(all_fault_.load(), operation);
  int64_t at = fail_at_.load();
  if (at != 0 && n == at && fail_at_.compare_exchange_strong(at, 0)) {
    return Error(one_fault_.load(), operation);
  }
  return absl::OkStatus();
}

#define HYSELAM_FAULT_POINT(operation) \
  if (absl::Status admitted = Admit(operation); !admitted.ok()) return admitted

absl::Status FaultyStore::CreateMap(const v1::MapInfo& info) {
  HYSELAM_FAULT_POINT("CreateMap");
  return store_->CreateMap(info);
}
absl::Status FaultyStore::DeleteMap(absl::string_view map_id) {
  HYSELAM_FAULT_POINT("DeleteMap");
  return store_->DeleteMap(map_id);
}
absl::StatusOr<v1::MapDelta> FaultyStore::CommitMapChange(
    absl::string_view map_id, storage::MapChange change) {
  HYSELAM_FAULT_POINT("CommitMapChange");
  return store_->CommitMapChange(map_id, std::move(change));
}
absl::Status FaultyStore::TrimChanges(absl::string_view map_id,
                                      int64_t up_to_version) {
  HYSELAM_FAULT_POINT("TrimChanges");
  return store_->TrimChanges(map_id, up_to_version);
}
absl::Status FaultyStore::PutDescription(absl::string_view map_id,
                                         const v1::StoredDescription& told) {
  HYSELAM_FAULT_POINT("PutDescription");
  return store_->PutDescription(map_id, told);
}
absl::Status FaultyStore::CreateRobot(const v1::Robot& robot) {
  HYSELAM_FAULT_POINT("CreateRobot");
  return store_->CreateRobot(robot);
}
absl::Status FaultyStore::RecordPose(const storage::PoseRecord& record) {
  HYSELAM_FAULT_POINT("RecordPose");
  return store_->RecordPose(record);
}
absl::Status FaultyStore::PruneVisits(int64_t before_nanos) {
  HYSELAM_FAULT_POINT("PruneVisits");
  return store_->PruneVisits(before_nanos);
}
absl::Status FaultyStore::PutDictionaryEntry(const v1::GenericObject& entry) {
  HYSELAM_FAULT_POINT("PutDictionaryEntry");
  return store_->PutDictionaryEntry(entry);
}
absl::Status FaultyStore::AddSignature(absl::string_view map_id,
                                       const v1::VisualSignature& signature) {
  HYSELAM_FAULT_POINT("AddSignature");
  return store_->AddSignature(map_id, signature);
}
absl::Status FaultyStore::PutClassifier(absl::string_view map_id,
                                        const v1::ClassifierInfo& info,
                                        absl::string_view model) {
  HYSELAM_FAULT_POINT("PutClassifier");
  return store_->PutClassifier(map_id, info, model);
}

#undef HYSELAM_FAULT_POINT

}  // namespace hyselam::testing
