// Colour profiles: which colours are which species (TOML files in assets/profiles/).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace analysis {

using Rgb = std::array<std::uint8_t, 3>;  // sRGB, 0..255

struct SpeciesColours {
  std::string name;
  std::vector<Rgb> colours;   // one or more reference colours (lit and shaded, say)
  double diameter_mm = 0.0;   // particle diameter; 0 = unknown (no random-mixture baseline)
};

struct ColourProfile {
  std::string name;
  std::vector<SpeciesColours> species;
  std::vector<Rgb> background;
  double rejection_distance = 25.0;  // CIELAB distance beyond which a pixel is unclassified
  double lightness_weight = 1.0;     // weight of ΔL² in the distance (< 1 tolerates uneven light)

  // Throws core::InputError naming the file, line and key on any bad or unknown entry.
  static ColourProfile load(const std::filesystem::path& file);
  std::string to_toml() const;
  // Checks internal consistency; `where` names the source in errors.
  void validate(const std::string& where) const;
};

}  // namespace analysis
