#include "core/assets.hpp"

#include <cstdlib>
#include <optional>

#include "core/error.hpp"
#include "core/process.hpp"

namespace core {
namespace fs = std::filesystem;
namespace {

// The folder holding assets/ and sample_images/: installed beside the executable, else the
// checkout when the executable lives in this build's tree.
std::optional<fs::path> data_root() {
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(self_executable(), ec);
  if (ec) return std::nullopt;
  const fs::path installed = exe.parent_path().parent_path() / "share" / "segheap";
  if (fs::is_directory(installed / "assets", ec)) return installed;
  const fs::path build = fs::weakly_canonical(SEGHEAP_BINARY_DIR, ec);
  if (ec) return std::nullopt;
  const auto rel = exe.lexically_relative(build);
  if (!rel.empty() && *rel.begin() != ".." && fs::is_directory(fs::path(SEGHEAP_SOURCE_DIR) / "assets", ec))
    return fs::path(SEGHEAP_SOURCE_DIR);
  return std::nullopt;
}

const char* env_assets() {
  const char* env = std::getenv("SEGHEAP_ASSETS");
  return env && *env ? env : nullptr;
}

}  // namespace

fs::path assets_dir() {
  if (const char* env = env_assets()) {
    if (!fs::is_directory(env)) throw InputError("SEGHEAP_ASSETS", std::string("no such folder: ") + env);
    return env;
  }
  if (const auto root = data_root()) return *root / "assets";
  throw InputError("SEGHEAP_ASSETS", "cannot find segheap's assets (looked in " +
                                         (self_executable().parent_path().parent_path() / "share/segheap/assets").string() +
                                         "); set SEGHEAP_ASSETS");
}

fs::path asset(const std::string& relative) {
  const auto p = assets_dir() / relative;
  if (!fs::exists(p)) throw InputError(p.string(), "shipped asset is missing");
  return p;
}

fs::path sample_images_dir() {
  std::error_code ec;
  if (const char* env = env_assets()) {
    const fs::path beside = fs::path(env).parent_path() / "sample_images";
    if (fs::is_directory(beside, ec)) return beside;
  }
  if (const auto root = data_root(); root && fs::is_directory(*root / "sample_images", ec)) return *root / "sample_images";
  throw InputError("SEGHEAP_ASSETS", "cannot find segheap's sample images (the folder sample_images beside its assets)");
}

}  // namespace core
