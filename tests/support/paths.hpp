// Where tests find the shared third-party data and a scratch folder of their own.
#pragma once
#include <filesystem>
#include <string>
#include <unistd.h>

namespace testing_support {

// ../shared beside the checkout (present in CI, maybe absent in a user's clone).
inline std::filesystem::path shared_dir() {
  return std::filesystem::path(SEGHEAP_SOURCE_DIR).parent_path() / "shared";
}
inline bool have_shared() { return std::filesystem::is_directory(shared_dir() / "data"); }

// A fresh, empty scratch folder named after the test.
inline std::filesystem::path scratch(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("segheap-test-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace testing_support
