#include "study/study_file.hpp"

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "analysis/grey_levels.hpp"
#include "analysis/transparent_split.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "scenario/scenario_files.hpp"

namespace study {

namespace {
// file:line: key for a node, as every segheap error
struct Where {
  std::string file;
  std::string operator()(const toml::node* n, const std::string& key) const {
    return file + ":" + std::to_string(n ? n->source().begin.line : 0) + ": " + key;
  }
};

void reject_unknown(const toml::table& t, const std::set<std::string>& known, const Where& at, const std::string& prefix) {
  for (auto&& [k, v] : t)
    if (!known.count(std::string(k.str()))) throw core::InputError(at(&v, prefix + std::string(k.str())), "unknown key");
}

double number(const toml::table& t, const std::string& key, double fallback, const Where& at, const std::string& prefix) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  const auto v = n->value<double>();
  if (!v || !std::isfinite(*v)) throw core::InputError(at(n, prefix + key), "expected a finite number");
  return *v;
}

std::string text(const toml::table& t, const std::string& key, const Where& at, const std::string& prefix,
                 std::optional<std::string> fallback = std::nullopt) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (fallback) return *fallback;
    throw core::InputError(at(&t, prefix + key), "missing (a string)");
  }
  const auto v = n->value<std::string>();
  if (!v) throw core::InputError(at(n, prefix + key), "expected a string");
  return *v;
}

std::vector<double> numbers(const toml::node* n, const std::string& key, const Where& at) {
  const auto* a = n->as_array();
  if (!a || a->empty()) throw core::InputError(at(n, key), "expected a list of numbers");
  std::vector<double> out;
  for (const auto& e : *a) {
    const auto v = e.value<double>();
    if (!v || !std::isfinite(*v)) throw core::InputError(at(n, key), "expected a list of numbers");
    out.push_back(*v);
  }
  return out;
}
}  // namespace

StudySpec read_study(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::is_regular_file(file)) throw core::InputError(name, "no such study file");
  const toml::table root = scenario::parse(core::read_text_file(name, name), name);
  const Where at{name};
  reject_unknown(root, {"name", "scale", "replicas", "model", "analysis", "experiment"}, at, "");
  StudySpec s;
  s.file = file;
  s.name = text(root, "name", at, "");
  if (s.name.empty()) throw core::InputError(at(root.get("name"), "name"), "must not be empty");
  s.scale = number(root, "scale", 1, at, "");
  if (!(s.scale > 0 && s.scale <= 1)) throw core::InputError(at(root.get("scale"), "scale"), "must be in (0, 1]");
  const double replicas = number(root, "replicas", 1, at, "");
  if (!(replicas >= 1 && replicas == std::floor(replicas) && replicas <= 1000))
    throw core::InputError(at(root.get("replicas"), "replicas"), "must be a whole number from 1 to 1000");
  s.replicas = int(replicas);

  const toml::node* models = root.get("model");
  if (!models || !models->is_array_of_tables()) throw core::InputError(at(models ? models : &root, "model"), "expected [[model]] tables");
  std::set<std::string> names;
  std::vector<StudyModel> listed;
  int idx = 0;
  for (const auto& e : *models->as_array()) {
    const auto& t = *e.as_table();
    const std::string prefix = "model[" + std::to_string(idx++) + "].";
    reject_unknown(t, {"name", "scenario", "snapshot", "calibrate", "reference"}, at, prefix);
    StudyModel m;
    m.name = text(t, "name", at, prefix);
    if (m.name.empty() || core::file_safe(m.name) != m.name)
      throw core::InputError(at(t.get("name"), prefix + "name"), "use letters, digits, - and _ (it names folders)");
    if (!names.insert(m.name).second) throw core::InputError(at(t.get("name"), prefix + "name"), "model '" + m.name + "' given twice");
    const toml::node* snap = t.get("snapshot");
    if (t.get("scenario") && snap)
      throw core::InputError(at(snap, prefix + "snapshot"), "give a scenario (heaps to run) or snapshots (heaps formed), not both");
    if (snap) {
      std::vector<std::string> given;
      if (auto v = snap->value<std::string>()) given.push_back(*v);
      else if (const auto* a = snap->as_array(); a && !a->empty())
        for (const auto& e : *a) {
          const auto v = e.value<std::string>();
          if (!v) throw core::InputError(at(snap, prefix + "snapshot"), "expected a file name or a list of them (one per replica)");
          given.push_back(*v);
        }
      else throw core::InputError(at(snap, prefix + "snapshot"), "expected a file name or a list of them (one per replica)");
      for (const auto& g : given) {
        m.snapshots.push_back(scenario::resolve_path(g, file.parent_path()));
        if (!std::filesystem::is_regular_file(m.snapshots.back()))
          throw core::InputError(at(snap, prefix + "snapshot"), "no such snapshot file '" + g + "'");
      }
      if (t.get("calibrate"))
        throw core::InputError(at(t.get("calibrate"), prefix + "calibrate"), "a model given by snapshots is not run, so it cannot be calibrated");
    } else {
      const std::string sc = text(t, "scenario", at, prefix);
      m.scenario = scenario::resolve_path(sc, file.parent_path());
      if (!std::filesystem::is_regular_file(m.scenario))
        throw core::InputError(at(t.get("scenario"), prefix + "scenario"), "no such scenario file '" + sc + "'");
    }
    if (t.get("reference")) m.reference = text(t, "reference", at, prefix);
    if (const toml::node* cal = t.get("calibrate")) {
      const auto* ct = cal->as_table();
      if (!ct) throw core::InputError(at(cal, prefix + "calibrate"), "expected { target = MODEL or DEGREES, values = [...] }");
      reject_unknown(*ct, {"target", "values", "fit"}, at, prefix + "calibrate.");
      ModelCalibration c;
      const toml::node* target = ct->get("target");
      if (!target) throw core::InputError(at(cal, prefix + "calibrate.target"), "missing (a model's name or an angle in degrees)");
      if (auto v = target->value<std::string>()) c.target_model = *v;
      else if (auto d = target->value<double>(); d && *d > 0 && *d < 90) c.target_deg = *d;
      else throw core::InputError(at(target, prefix + "calibrate.target"), "expected a model's name or an angle between 0 and 90 degrees");
      if (const toml::node* v = ct->get("values")) c.values = numbers(v, prefix + "calibrate.values", at);
      const std::string fit = text(*ct, "fit", at, prefix + "calibrate.", std::string("linear"));
      if (fit == "linear") c.fit_degree = 1;
      else if (fit == "quadratic") c.fit_degree = 2;
      else throw core::InputError(at(ct->get("fit"), prefix + "calibrate.fit"), "expected \"linear\" or \"quadratic\"");
      // checked here, not when the calibration starts (hours later, after its target's heaps)
      for (double v : c.values)
        if (!(v >= 0 && v < 1))
          throw core::InputError(at(ct->get("values"), prefix + "calibrate.values"), "rolling friction values must be in [0, 1)");
      if (std::set<double>(c.values.begin(), c.values.end()).size() != c.values.size())
        throw core::InputError(at(ct->get("values"), prefix + "calibrate.values"), "a value is given twice");
      if (c.values.size() < std::size_t(c.fit_degree) + 2)
        throw core::InputError(at(ct->get("values"), prefix + "calibrate.values"),
                               "the fit needs at least " + std::to_string(c.fit_degree + 2) + " values");
      m.calibrate = c;
      if (!m.reference && c.target_model) m.reference = c.target_model;
    }
    listed.push_back(m);
  }
  // targets must name another model, without cycles: order so every target comes first
  for (const auto& m : listed)
    if (m.calibrate && m.calibrate->target_model) {
      if (!names.count(*m.calibrate->target_model))
        throw core::InputError(name, "model " + m.name + ": calibrate.target names no model ('" + *m.calibrate->target_model + "')");
      if (*m.calibrate->target_model == m.name) throw core::InputError(name, "model " + m.name + ": calibrate.target is itself");
    }
  for (const auto& m : listed)
    if (m.reference && (!names.count(*m.reference) || *m.reference == m.name))
      throw core::InputError(name, "model " + m.name + ": reference names no other model ('" + *m.reference + "')");
  std::set<std::string> placed;
  while (s.models.size() < listed.size()) {
    bool progress = false;
    for (const auto& m : listed)
      if (!placed.count(m.name) && (!m.calibrate || !m.calibrate->target_model || placed.count(*m.calibrate->target_model))) {
        s.models.push_back(m), placed.insert(m.name), progress = true;
      }
    if (!progress) throw core::InputError(name, "the models' calibrate.target form a cycle");
  }

  if (const toml::node* an = root.get("analysis")) {
    const auto* t = an->as_table();
    if (!t) throw core::InputError(at(an, "analysis"), "expected an [analysis] table");
    reject_unknown(*t, {"bin_mm", "min_coverage", "realisations", "px_per_mm", "layers", "seed"}, at, "analysis.");
    auto& a = s.analysis;
    a.bin_mm = number(*t, "bin_mm", a.bin_mm, at, "analysis.");
    if (!(a.bin_mm > 0)) throw core::InputError(at(t->get("bin_mm"), "analysis.bin_mm"), "must be > 0");
    a.min_coverage = number(*t, "min_coverage", a.min_coverage, at, "analysis.");
    if (!(a.min_coverage > 0 && a.min_coverage <= 1)) throw core::InputError(at(t->get("min_coverage"), "analysis.min_coverage"), "must be in (0, 1]");
    a.px_per_mm = number(*t, "px_per_mm", a.px_per_mm, at, "analysis.");
    if (!(a.px_per_mm > 0 && a.px_per_mm <= 100)) throw core::InputError(at(t->get("px_per_mm"), "analysis.px_per_mm"), "must be in (0, 100]");
    const double r = number(*t, "realisations", a.realisations, at, "analysis.");
    if (!(r >= 1 && r == std::floor(r) && r <= 100000)) throw core::InputError(at(t->get("realisations"), "analysis.realisations"), "must be a whole number from 1 to 100000");
    a.realisations = int(r);
    const double seed = number(*t, "seed", double(a.seed), at, "analysis.");
    if (!(seed >= 0 && seed == std::floor(seed))) throw core::InputError(at(t->get("seed"), "analysis.seed"), "must be a whole number >= 0");
    a.seed = static_cast<unsigned long>(seed);
    if (const toml::node* l = t->get("layers")) {
      const auto* arr = l->as_array();
      if (!arr || arr->size() < 2) throw core::InputError(at(l, "analysis.layers"), "expected two or more \"NAME:FROM_MM:TO_MM\" (front first, middle last)");
      a.layers.clear();
      for (const auto& e : *arr) {
        const auto v = e.value<std::string>();
        if (!v || core::split(*v, ':').size() != 3) throw core::InputError(at(l, "analysis.layers"), "expected \"NAME:FROM_MM:TO_MM\" strings");
        a.layers.push_back(*v);
      }
    }
  }
  if (const toml::node* ex = root.get("experiment")) {
    const auto* t = ex->as_table();
    if (!t) throw core::InputError(at(ex, "experiment"), "expected an [experiment] table");
    reject_unknown(*t,
                   {"photo", "corners", "box_mm", "unmix", "deglare", "glare_reference", "profile", "grey_threshold",
                    "transparent", "jpeg_colour"},
                   at, "experiment.");
    StudyExperiment e;
    const std::string photo = text(*t, "photo", at, "experiment.");
    e.photo = scenario::resolve_path(photo, file.parent_path());
    if (!std::filesystem::is_regular_file(e.photo)) throw core::InputError(at(t->get("photo"), "experiment.photo"), "no such image '" + photo + "'");
    e.corners = text(*t, "corners", at, "experiment.");
    core::parse_points(e.corners, at(t->get("corners"), "experiment.corners"));
    const toml::node* box = t->get("box_mm");
    if (!box) throw core::InputError(at(t, "experiment.box_mm"), "missing ([width, height] of the box interior)");
    const auto b = numbers(box, "experiment.box_mm", at);
    if (b.size() != 2 || !(b[0] > 0 && b[1] > 0)) throw core::InputError(at(box, "experiment.box_mm"), "expected [width, height] > 0");
    e.box_w_mm = b[0], e.box_h_mm = b[1];
    if (const toml::node* n = t->get("unmix")) {
      const std::string where = at(n, "experiment.unmix");
      if (n->is_boolean()) e.unmix = n->as_boolean()->get() ? "labels" : "";
      else if (const auto mode = n->value<std::string>(); mode && (*mode == "labels" || *mode == "shares")) e.unmix = *mode;
      else throw core::InputError(where, "expected true, false, \"labels\" or \"shares\"");
    }
    if (const toml::node* n = t->get("deglare")) {
      if (!n->is_boolean()) throw core::InputError(at(n, "experiment.deglare"), "expected true or false");
      e.deglare = n->as_boolean()->get();
    }
    if (t->get("glare_reference")) {
      const std::string reference = text(*t, "glare_reference", at, "experiment.");
      e.glare_reference = scenario::resolve_path(reference, file.parent_path());
      if (!std::filesystem::is_regular_file(e.glare_reference))
        throw core::InputError(at(t->get("glare_reference"), "experiment.glare_reference"), "no such image '" + reference + "'");
    }
    if (t->get("profile")) {
      const std::string profile = text(*t, "profile", at, "experiment.");
      e.profile = scenario::resolve_path(profile, file.parent_path());
      if (!std::filesystem::is_regular_file(e.profile))
        throw core::InputError(at(t->get("profile"), "experiment.profile"), "no such profile '" + profile + "'");
    }
    if (const toml::node* g = t->get("grey_threshold")) {
      const std::string where = at(g, "experiment.grey_threshold");
      if (const auto level = g->value<std::int64_t>(); level && g->is_integer()) e.grey_threshold = std::to_string(*level);
      else if (const auto word = g->value<std::string>()) e.grey_threshold = *word;
      else throw core::InputError(where, "expected \"auto\", \"profile\" or a grey level 0-254");
      try {
        analysis::GreyThreshold::parse(e.grey_threshold);
      } catch (const core::InputError& bad) {
        throw core::InputError(where, bad.message());
      }
    }
    if (t->get("transparent")) {
      e.transparent = text(*t, "transparent", at, "experiment.");
      try {
        analysis::TransparentOption::parse(e.transparent);
      } catch (const core::InputError& bad) {
        throw core::InputError(at(t->get("transparent"), "experiment.transparent"), bad.message());
      }
    }
    if (t->get("jpeg_colour")) {
      e.jpeg_colour = text(*t, "jpeg_colour", at, "experiment.");
      if (e.jpeg_colour != "guided" && e.jpeg_colour != "libjpeg")
        throw core::InputError(at(t->get("jpeg_colour"), "experiment.jpeg_colour"), "expected \"guided\" or \"libjpeg\"");
    }
    s.experiment = e;
  }
  return s;
}

}  // namespace study
