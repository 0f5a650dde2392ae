// A CLI's --json output read back into the message it printed.
#ifndef HYSELAM_TESTS_TESTING_JSON_H_
#define HYSELAM_TESTS_TESTING_JSON_H_

#include "google/protobuf/util/json_util.h"
#include <gtest/gtest.h>

#include "tests/testing/process.h"

namespace hyselam::testing {

// The message in `result.out`; a parse failure fails the test and says
// what was printed.
template <typename Message>
Message FromJson(const RunResult& result) {
  Message message;
  auto status = google::protobuf::util::JsonStringToMessage(result.out, &message);
  EXPECT_TRUE(status.ok()) << status << "\nstdout was:\n" << result.out;
  return message;
}

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_JSON_H_
