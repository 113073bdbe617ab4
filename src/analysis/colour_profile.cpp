#include "analysis/colour_profile.hpp"

#include <cmath>

#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "analysis/labels.hpp"
#include "core/error.hpp"

namespace analysis {
namespace {

std::string at(const std::string& file, const toml::node& node, const std::string& key) {
  return file + ":" + std::to_string(node.source().begin.line) + ": " + key;
}

void reject_unknown_keys(const std::string& file, const toml::table& t,
                         const std::set<std::string>& known, const std::string& prefix) {
  for (const auto& [k, v] : t) {
    if (!known.count(std::string(k.str())))
      throw core::InputError(at(file, v, prefix + std::string(k.str())), "unknown key");
  }
}

Rgb parse_rgb(const std::string& file, const toml::node& node, const std::string& key) {
  const auto* arr = node.as_array();
  if (!arr || arr->size() != 3) throw core::InputError(at(file, node, key), "expected [r, g, b] with 0..255 values");
  Rgb c{};
  for (std::size_t i = 0; i < 3; ++i) {
    // read as a double: toml++'s own float -> integer conversion casts before it checks the range
    auto v = (*arr)[i].value<double>();
    if (!v || !(*v >= 0 && *v <= 255) || *v != std::floor(*v))
      throw core::InputError(at(file, node, key), "expected [r, g, b] with 0..255 values");
    c[i] = static_cast<std::uint8_t>(*v);
  }
  return c;
}

std::vector<Rgb> parse_colours(const std::string& file, const toml::table& t, const std::string& prefix) {
  std::vector<Rgb> out;
  if (const auto* one = t.get("colour")) out.push_back(parse_rgb(file, *one, prefix + "colour"));
  if (const auto* many = t.get("colours")) {
    const auto* arr = many->as_array();
    if (!arr) throw core::InputError(at(file, *many, prefix + "colours"), "expected a list of [r, g, b]");
    for (std::size_t i = 0; i < arr->size(); ++i)
      out.push_back(parse_rgb(file, (*arr)[i], prefix + "colours[" + std::to_string(i) + "]"));
  }
  return out;
}

double parse_number(const std::string& file, const toml::node& node, const std::string& key) {
  auto v = node.value<double>();
  if (!v) throw core::InputError(at(file, node, key), "expected a number");
  return *v;
}

std::string rgb_text(const Rgb& c) {
  return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + "]";
}

}  // namespace

ColourProfile ColourProfile::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    if (!std::filesystem::exists(path)) throw core::InputError(file, "no such profile file");
    throw core::InputError(file + ":" + std::to_string(e.source().begin.line), std::string(e.description()));
  }
  reject_unknown_keys(file, root, {"name", "species", "background", "rejection_distance", "lightness_weight"}, "");
  ColourProfile p;
  p.name = root["name"].value_or(path.stem().string());
  if (const auto* n = root.get("rejection_distance")) p.rejection_distance = parse_number(file, *n, "rejection_distance");
  if (const auto* n = root.get("lightness_weight")) p.lightness_weight = parse_number(file, *n, "lightness_weight");
  const auto* species = root.get("species");
  if (!species || !species->is_array_of_tables())
    throw core::InputError(file, "needs [[species]] tables (name, colour, diameter_mm)");
  std::size_t i = 0;
  for (const auto& node : *species->as_array()) {
    const auto& t = *node.as_table();
    const std::string prefix = "species[" + std::to_string(i++) + "].";
    reject_unknown_keys(file, t, {"name", "colour", "colours", "diameter_mm"}, prefix);
    SpeciesColours s;
    auto name = t["name"].value<std::string>();
    if (!name || name->empty()) throw core::InputError(at(file, t, prefix + "name"), "missing species name");
    s.name = *name;
    s.colours = parse_colours(file, t, prefix);
    if (s.colours.empty()) throw core::InputError(at(file, t, prefix + "colour"), "missing reference colour");
    if (const auto* d = t.get("diameter_mm")) {
      s.diameter_mm = parse_number(file, *d, prefix + "diameter_mm");
      if (s.diameter_mm <= 0) throw core::InputError(at(file, *d, prefix + "diameter_mm"), "must be > 0");
    }
    p.species.push_back(s);
  }
  if (const auto* bg = root.get("background")) {
    const auto* t = bg->as_table();
    if (!t) throw core::InputError(at(file, *bg, "background"), "expected a table with colour or colours");
    reject_unknown_keys(file, *t, {"colour", "colours"}, "background.");
    p.background = parse_colours(file, *t, "background.");
  }
  p.validate(file);
  return p;
}

void ColourProfile::validate(const std::string& where) const {
  if (species.empty()) throw core::InputError(where, "profile names no species");
  if (species.size() > kMaxSpecies) throw core::InputError(where, "at most 16 species");
  std::set<std::string> names;
  for (const auto& s : species)
    if (!names.insert(s.name).second) throw core::InputError(where, "species '" + s.name + "' named twice");
  if (!(rejection_distance > 0)) throw core::InputError(where + ": rejection_distance", "must be > 0");
  if (!(lightness_weight >= 0)) throw core::InputError(where + ": lightness_weight", "must be >= 0");
}

std::string ColourProfile::to_toml() const {
  std::ostringstream o;
  o << "# segheap colour profile: reference colours (sRGB) per species, classified in CIELAB.\n";
  o << "name = \"" << name << "\"\n";
  o << "rejection_distance = " << rejection_distance << "   # CIELAB distance; farther pixels are unclassified\n";
  o << "lightness_weight = " << lightness_weight << "\n";
  for (const auto& s : species) {
    o << "\n[[species]]\nname = \"" << s.name << "\"\ncolours = [";
    for (std::size_t i = 0; i < s.colours.size(); ++i) o << (i ? ", " : "") << rgb_text(s.colours[i]);
    o << "]\n";
    if (s.diameter_mm > 0) o << "diameter_mm = " << s.diameter_mm << "\n";
  }
  if (!background.empty()) {
    o << "\n[background]\ncolours = [";
    for (std::size_t i = 0; i < background.size(); ++i) o << (i ? ", " : "") << rgb_text(background[i]);
    o << "]\n";
  }
  return o.str();
}

}  // namespace analysis
