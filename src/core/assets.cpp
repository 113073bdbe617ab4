#include "core/assets.hpp"

#include <cstdlib>

#include "core/error.hpp"

namespace core {

std::filesystem::path assets_dir() {
  if (const char* env = std::getenv("SEGHEAP_ASSETS"); env && *env) {
    if (!std::filesystem::is_directory(env)) throw InputError("SEGHEAP_ASSETS", std::string("no such folder: ") + env);
    return env;
  }
  const std::filesystem::path src = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "assets";
  if (std::filesystem::is_directory(src)) return src;
  throw InputError("SEGHEAP_ASSETS", "cannot find segheap's assets folder; set SEGHEAP_ASSETS");
}

std::filesystem::path asset(const std::string& relative) {
  const auto p = assets_dir() / relative;
  if (!std::filesystem::exists(p)) throw InputError(p.string(), "shipped asset is missing");
  return p;
}

}  // namespace core
