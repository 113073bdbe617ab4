#include "snapshot/liggghts_map.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"

namespace snapshot {

namespace {
constexpr const char* kFormat = "segheap-liggghts-map";
constexpr int kMapVersion = 1;

nlohmann::json vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

std::string encode_map(const LiggghtsMap& map) {
  using nlohmann::json;
  const Snapshot& s = map.skeleton;
  json j;
  j["format"] = kFormat;
  j["version"] = kMapVersion;
  j["segheap"] = map.segheap_version;
  j["scenario"] = map.scenario;
  j["time_step"] = map.time_step;
  j["multisphere"] = map.multisphere;
  j["container"] = s.has_container ? json{{"min", vec(s.container_min)}, {"max", vec(s.container_max)}} : json(nullptr);
  j["atom_types"] = json::array();
  for (std::size_t k = 0; k < s.materials.size(); ++k) {
    const auto& m = s.materials[k];
    j["atom_types"].push_back({{"type", k + 1},
                               {"material", m.name},
                               {"density", m.density},
                               {"colour", m.has_colour ? json{m.colour[0], m.colour[1], m.colour[2]} : json(nullptr)}});
  }
  j["templates"] = json::array();
  for (std::size_t k = 0; k < s.shapes.size(); ++k) {
    const auto& sh = s.shapes[k];
    json spheres = json::array();
    for (const auto& sp : sh.spheres) spheres.push_back({sp[0], sp[1], sp[2], sp[3]});
    j["templates"].push_back({{"type", k + 1},
                              {"shape", sh.name},
                              {"atom_type", sh.material + 1},
                              {"mass", sh.mass},
                              {"inertia", vec(sh.inertia)},
                              {"spheres", spheres}});
  }
  return j.dump(1) + "\n";
}

LiggghtsMap decode_map(const std::string& text, const std::string& where) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw core::InputError(where, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw core::InputError(where, "not a segheap type map (format \"segheap-liggghts-map\"; made by segheap export liggghts)");
  if (j.value("version", 0) != kMapVersion)
    throw core::InputError(where, "type map version " + j.value("version", json(0)).dump() + " is not supported (expected 1)");
  LiggghtsMap map;
  try {
    map.segheap_version = j.at("segheap").get<std::string>();
    map.scenario = j.at("scenario").get<std::string>();
    map.time_step = j.at("time_step").get<double>();
    map.multisphere = j.at("multisphere").get<bool>();
    Snapshot& s = map.skeleton;
    if (!j.at("container").is_null()) {
      s.has_container = true;
      s.container_min = j.at("container").at("min").get<std::array<double, 3>>();
      s.container_max = j.at("container").at("max").get<std::array<double, 3>>();
    }
    for (const auto& a : j.at("atom_types")) {
      MaterialInfo m;
      m.name = a.at("material").get<std::string>();
      m.density = a.at("density").get<double>();
      if (!a.at("colour").is_null()) {
        m.has_colour = true;
        m.colour = a.at("colour").get<std::array<std::uint8_t, 3>>();
      }
      if (a.at("type").get<std::size_t>() != s.materials.size() + 1)
        throw core::InputError(where, "atom_types must list types 1, 2, ... in order");
      s.materials.push_back(m);
    }
    for (const auto& t : j.at("templates")) {
      ShapeInfo sh;
      sh.name = t.at("shape").get<std::string>();
      const auto atom_type = t.at("atom_type").get<std::size_t>();
      if (atom_type < 1 || atom_type > s.materials.size())
        throw core::InputError(where, "template " + sh.name + ": atom_type " + std::to_string(atom_type) + " is not listed");
      if (t.at("type").get<std::size_t>() != s.shapes.size() + 1)
        throw core::InputError(where, "templates must list types 1, 2, ... in order");
      sh.material = static_cast<std::uint32_t>(atom_type - 1);
      sh.mass = t.at("mass").get<double>();
      sh.inertia = t.at("inertia").get<std::array<double, 3>>();
      for (const auto& sp : t.at("spheres")) sh.spheres.push_back(sp.get<std::array<double, 4>>());
      if (sh.spheres.empty()) throw core::InputError(where, "template " + sh.name + " has no spheres");
      s.shapes.push_back(sh);
    }
  } catch (const json::exception& e) {
    throw core::InputError(where, std::string("malformed type map: ") + e.what());
  }
  if (!(map.time_step > 0)) throw core::InputError(where, "time_step must be > 0");
  return map;
}

LiggghtsMap read_map(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::InputError(file.string(), "cannot open the type map");
  std::ostringstream text;
  text << in.rdbuf();
  return decode_map(text.str(), file.string());
}

}  // namespace snapshot
