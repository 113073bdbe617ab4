#include "scenario/variant.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_files.hpp"

namespace scenario {

namespace {
toml::array& array_of_tables(toml::table& root, const std::string& key) {
  if (!root.contains(key)) root.insert(key, toml::array{});
  return *root[key].as_array();
}

void make_absolute(toml::table& t, const std::filesystem::path& base) {
  if (const auto f = t["file"].value<std::string>())
    t.insert_or_assign("file", std::filesystem::absolute(resolve_path(*f, base)).lexically_normal().string());
}
}  // namespace

namespace {
// The scenario's table with its includes appended, paths absolute and `edits` applied;
// `what` gets one comment line per edit.
toml::table edited_table(const std::filesystem::path& file, const ScenarioEdits& edits, std::string& what) {
  const std::string name = file.string();
  const dem::Model model = load_scenario(file);  // the scenario as written must load
  std::set<std::string> particle_materials;
  for (const auto& s : model.shapes) particle_materials.insert(model.materials[s.material].name);

  toml::table root = parse(core::read_text_file(name, name), name);
  const auto base = file.parent_path();
  for (auto& part : load_includes(root, name, base))
    for (auto&& [key, node] : part)
      for (auto& t : *node.as_array()) array_of_tables(root, std::string(key.str())).push_back(*t.as_table());
  root.erase("include");
  for (const char* key : {"shape", "wall"})
    if (auto* a = root[key].as_array())
      for (auto& t : *a) make_absolute(*t.as_table(), base);

  if (edits.rolling_friction) {
    auto* pairs = root["interaction"].as_array();
    int edited = 0;
    for (auto& node : *pairs) {
      auto& t = *node.as_table();
      bool particle = false;
      if (auto* m = t["materials"].as_array())
        for (auto& e : *m)
          if (auto v = e.value<std::string>(); v && particle_materials.count(*v)) particle = true;
      if (!particle) continue;
      const std::string rolling = t["rolling_model"].value_or(std::string("none"));
      if (rolling == "none")
        throw core::InputError(name, "interaction " + t["materials"][0].value_or(std::string("?")) + "-" +
                                         t["materials"][1].value_or(std::string("?")) +
                                         " has rolling_model \"none\": its rolling friction does nothing (set \"cdt\" or \"epsd\")");
      t.insert_or_assign("rolling_friction", *edits.rolling_friction);
      ++edited;
    }
    std::ostringstream w;
    w << "rolling_friction = " << *edits.rolling_friction << " on " << edited << " particle pair" << (edited == 1 ? "" : "s");
    what += "\n#   " + w.str();
  }
  if (edits.poured_shape) {
    const std::string& to = *edits.poured_shape;
    std::set<std::string> poured;
    auto* factories = root["factory"].as_array();
    if (factories)
      for (auto& f : *factories)
        if (auto* mix = (*f.as_table())["mix"].as_array())
          for (auto& e : *mix)
            if (auto v = (*e.as_table())["shape"].value<std::string>()) poured.insert(*v);
    if (poured.size() != 1)
      throw core::InputError(name, "to swap the shape poured, the factories must pour one shape (they pour " +
                                       std::to_string(poured.size()) + ")");
    bool defined = false;
    for (const auto& sh : model.shapes) defined |= sh.name == to;
    if (!defined) {
      std::string lower = to;
      for (auto& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      const auto template_file = resolve_path("clumps/" + lower + ".toml", base);
      if (!std::filesystem::exists(template_file))
        throw core::InputError(name, "shape '" + to + "' is neither in the scenario nor a shipped template (assets/clumps/" +
                                         lower + ".toml)");
      toml::table shape;
      shape.insert("file", std::filesystem::absolute(template_file).lexically_normal().string());
      array_of_tables(root, "shape").push_back(std::move(shape));
    }
    for (auto& f : *factories)
      if (auto* mix = (*f.as_table())["mix"].as_array())
        for (auto& e : *mix) e.as_table()->insert_or_assign("shape", to);
    what += "\n#   the factories pour " + core::one_line(to) + " instead of " + core::one_line(*poured.begin());
  }
  if (edits.width_scale) {
    const double sc = *edits.width_scale;
    if (!(sc > 0 && std::isfinite(sc))) throw core::InputError(name, "width scale must be > 0");
    auto* walls = root["wall"].as_array();
    toml::table* box = nullptr;
    if (walls)
      for (auto& w : *walls) {
        auto& t = *w.as_table();
        const std::string type = t["type"].value_or(std::string());
        if (type == "mesh") throw core::InputError(name, "a scenario with a mesh wall cannot be scaled (its mesh does not follow)");
        if (type == "box") {
          if (box) throw core::InputError(name, "a scaled scenario needs exactly one box wall (it has several)");
          box = &t;
        }
      }
    if (!box) throw core::InputError(name, "a scaled scenario needs a box wall (its width is what scales)");
    auto at = [](toml::node_view<toml::node> v, std::size_t k) { return v[k].value_or(0.0); };
    auto set_at = [](toml::node_view<toml::node> v, std::size_t k, double x) {
      if (auto* a = v.as_array(); a && a->size() > k) a->replace(a->cbegin() + std::ptrdiff_t(k), x);  // an integer becomes a float
    };
    const double x0 = at((*box)["min"], 0), x1 = at((*box)["max"], 0), z0 = at((*box)["min"], 2), z1 = at((*box)["max"], 2);
    const double width = x1 - x0, shift = (sc - 1) * width / 2;  // the centre moves by this
    // heights too: the drop from the feed onto the heap is what spreads a heap, so the feed
    // (funnel and factories, as one) comes down by what scaling its height above the floor
    // asks; the funnel's own shape stays
    double feed_z = std::numeric_limits<double>::quiet_NaN();
    for (auto& w : *walls)
      if ((*w.as_table())["type"].value_or(std::string()) == "funnel") feed_z = at((*w.as_table())["outlet_centre"], 2);
    if (std::isnan(feed_z))
      if (auto* factories = root["factory"].as_array())
        for (auto& f : *factories)
          if (auto* reg = (*f.as_table())["region"].as_table())
            for (const char* k : {"base", "min"})
              if (reg->contains(k)) feed_z = std::isnan(feed_z) ? at((*reg)[k], 2) : std::min(feed_z, at((*reg)[k], 2));
    const double drop = std::isnan(feed_z) ? 0 : (sc - 1) * (feed_z - z0);
    set_at((*box)["max"], 0, x0 + sc * width);
    set_at((*box)["max"], 2, z0 + sc * (z1 - z0));
    for (auto& w : *walls) {
      auto& t = *w.as_table();
      if (t["type"].value_or(std::string()) == "funnel") {
        set_at(t["outlet_centre"], 0, at(t["outlet_centre"], 0) + shift);
        set_at(t["outlet_centre"], 2, at(t["outlet_centre"], 2) + drop);
      }
    }
    if (auto* sim = root["simulation"].as_table())
      if (auto* dom = (*sim)["domain"].as_table()) {
        set_at((*dom)["max"], 0, at((*dom)["max"], 0) - (1 - sc) * width);
        set_at((*dom)["max"], 2, std::max(at((*dom)["max"], 2) + drop, z0 + sc * (z1 - z0)));
      }
    const double area = sc * sc;
    if (auto* factories = root["factory"].as_array())
      for (auto& f : *factories) {
        auto& t = *f.as_table();
        if (auto* reg = t["region"].as_table())
          for (const char* k : {"base", "min", "max"})
            if (reg->contains(k)) {
              set_at((*reg)[k], 0, at((*reg)[k], 0) + shift);
              set_at((*reg)[k], 2, at((*reg)[k], 2) + drop);
            }
        if (auto* mix = t["mix"].as_array())
          for (auto& e : *mix) {
            auto& item = *e.as_table();
            // (a double: toml++ casts a float to an integer before checking its range; a count
            // that is no sensible number is left for the loader to refuse)
            if (auto c = item["count"].value<double>(); c && *c >= 0 && *c < 1e15 && *c == std::floor(*c))
              item.insert_or_assign("count", std::max<std::int64_t>(1, std::llround(*c * area)));
          }
        if (auto c = t["total_count"].value<double>()) t.insert_or_assign("total_count", std::max(1.0, std::round(*c * area)));
        for (const char* k : {"total_mass", "total_volume"})
          if (auto v = t[k].value<double>()) t.insert_or_assign(k, *v * area);
      }
    std::ostringstream w;
    w << "box width and height x " << sc << " (" << width * 1e3 << " -> " << sc * width * 1e3 << " mm wide), the feed moved "
      << drop * 1e3 << " mm in height, factory amounts x " << area;
    what += "\n#   " + w.str();
  }
  if (edits.seed) {
    if (!root.contains("simulation")) root.insert("simulation", toml::table{});
    root["simulation"].as_table()->insert_or_assign("seed", static_cast<std::int64_t>(*edits.seed));
    what += "\n#   simulation.seed = " + std::to_string(*edits.seed);
  }
  return root;
}
}  // namespace

std::string self_contained_scenario(const std::filesystem::path& file, const ScenarioEdits& edits) {
  std::string what;
  const toml::table root = edited_table(file, edits, what);
  const std::string name = file.string();
  const auto base = file.parent_path();
  std::ostringstream out;
  out << "# " << core::one_line(std::filesystem::absolute(file).lexically_normal().string())
      << " as one file (its includes appended, file paths absolute), written by segheap"
      << (what.empty() ? "" : "; changed:") << what << "\n\n"
      << root << "\n";
  const std::string text = out.str();
  compile_scenario_text(text, name + " (self-contained copy)", base);
  return text;
}

std::string interactions_include(const std::filesystem::path& file, const ScenarioEdits& edits, const std::string& header) {
  std::string what;
  const toml::table root = edited_table(file, edits, what);
  toml::table part;
  part.insert("interaction", *root["interaction"].as_array());
  std::ostringstream out;
  out << header << "\n" << part << "\n";
  return out.str();
}

}  // namespace scenario
