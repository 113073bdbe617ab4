// Finding the shipped data (assets: profiles, materials, scenarios, heaps; sample images)
// from wherever segheap runs, with no path of the machine it was built on:
// 1. $SEGHEAP_ASSETS, when set (the sample images then in its sibling sample_images/);
// 2. an installed copy: EXE/../share/segheap/{assets,sample_images}, EXE being this executable;
// 3. an executable inside its own build tree: the checkout it was built from.
#pragma once
#include <filesystem>
#include <string>

namespace core {

// Throws core::InputError naming SEGHEAP_ASSETS and where it looked when there is none.
std::filesystem::path assets_dir();
// assets_dir() / relative, which must exist.
std::filesystem::path asset(const std::string& relative);
// The shipped sample images (with their truth files); core::InputError when missing.
std::filesystem::path sample_images_dir();

}  // namespace core
