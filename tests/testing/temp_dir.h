// A temporary directory removed with everything in it when the object dies.
#ifndef HYSELAM_TESTS_TESTING_TEMP_DIR_H_
#define HYSELAM_TESTS_TESTING_TEMP_DIR_H_

#include <string>

namespace hyselam::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // path()/name
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace hyselam::testing

#endif  // HYSELAM_TESTS_TESTING_TEMP_DIR_H_
