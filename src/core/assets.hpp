// Finding the shipped assets (profiles, materials, scenarios) from wherever segheap runs.
#pragma once
#include <filesystem>
#include <string>

namespace core {

// The assets folder: $SEGHEAP_ASSETS if set, else the source tree's assets/ (this build's
// checkout). Throws core::InputError when neither exists.
std::filesystem::path assets_dir();
// assets_dir() / relative, which must exist.
std::filesystem::path asset(const std::string& relative);

}  // namespace core
