#include "server/common/ids.h"

#include <cctype>
#include <mutex>
#include <random>

namespace hyselam {

std::string NewId(absl::string_view prefix) {
  static std::mutex mutex;
  static std::mt19937_64 engine{std::random_device{}()};
  uint64_t bits;
  {
    std::lock_guard<std::mutex> lock(mutex);
    bits = engine();
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id(prefix);
  for (int i = 0; i < 12; ++i) {
    id.push_back(kHex[(bits >> (4 * i)) & 0xf]);
  }
  return id;
}

bool LooksLikeId(absl::string_view text, absl::string_view prefix) {
  if (text.size() != prefix.size() + 12 || text.substr(0, prefix.size()) != prefix) {
    return false;
  }
  for (char c : text.substr(prefix.size())) {
    if (!std::isxdigit(static_cast<unsigned char>(c)) ||
        std::isupper(static_cast<unsigned char>(c))) {
      return false;
    }
  }
  return true;
}

}  // namespace hyselam
