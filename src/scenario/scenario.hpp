// Scenario files (TOML, DESIGN.md) -> a validated, compiled dem::Model. Parse, validate and
// compile happen once, at load: a scenario either becomes a whole model or is refused with
// an error naming the file, line and key.
#pragma once
#include <filesystem>
#include <string>

#include "dem/model.hpp"

namespace scenario {

dem::Model load_scenario(const std::filesystem::path& file);
// The same from TOML text (`name` stands for the file in errors; relative shape files are
// looked up beside `base_dir`).
dem::Model compile_scenario_text(const std::string& toml_text, const std::string& name,
                                 const std::filesystem::path& base_dir = ".");

}  // namespace scenario
