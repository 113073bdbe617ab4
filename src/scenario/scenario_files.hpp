// Inside the scenario library: how a scenario's text and the files it names are read, shared
// by the loader and by self_contained_scenario so both see a scenario the same way.
#pragma once
#include <filesystem>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace scenario {

// TOML text -> table; a syntax error names `name` and the line.
toml::table parse(const std::string& text, const std::string& name);
// A path written in a scenario: relative to the scenario's folder `base`, else to the shipped
// assets (as "assets/clumps/x.toml" or "clumps/x.toml").
std::filesystem::path resolve_path(const std::string& rel, const std::filesystem::path& base);
// The tables of each `include`d file, in order (errors name the included file).
std::vector<toml::table> load_includes(const toml::table& root, const std::string& file, const std::filesystem::path& base);

}  // namespace scenario
