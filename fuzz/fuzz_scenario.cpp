// Scenario TOML: loaded and compiled (shapes' mass properties, factories, walls, the time
// step) as `segheap simulate` does before its first step; nothing is run. Includes are
// resolved against the shipped assets/scenarios/, so the shipped scenarios are whole seeds.
#include "core/assets.hpp"
#include "fuzz_support.hpp"
#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::fast_compile();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const auto base = core::assets_dir() / "scenarios";
  fuzz::expect_clean_errors([&] { scenario::compile_scenario_text(text, "scenario.toml", base); });
  return 0;
}
