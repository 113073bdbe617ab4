// Colour profile TOML (`analyse --profile FILE`), loaded and checked, then written back.
#include "analysis/colour_profile.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::scratch_file("profile.toml", data, size);
  fuzz::expect_clean_errors([&] { (void)analysis::ColourProfile::load(file).to_toml(); });
  return 0;
}
