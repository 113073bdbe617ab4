#include "report/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/invocation.hpp"
#include "core/error.hpp"
#include "report/gnuplot.hpp"
#include "report/index_json.hpp"

namespace report {

namespace {
using nlohmann::json;

// a CoV field: null (a species in no bin) is NaN
double number_or_nan(const json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

CompareEntry entry_of(const json& j, const std::string& tool, const std::string& input, const std::string& where) {
  CompareEntry e;
  e.tool = tool;
  e.input = input;
  e.bin_mm = j.at("bin_mm").get<double>();
  e.bins_used = j.at("bins_used").get<std::size_t>();
  for (const auto& s : j.at("species")) {
    CompareSpecies cs;
    cs.name = s.at("name").get<std::string>();
    cs.fraction = s.at("fraction").get<double>();
    cs.cov = number_or_nan(s.at("cov"));
    e.species.push_back(cs);
  }
  // a block's per-species entries ({name, ...} in its "species") given to `take` with the
  // species they belong to
  auto per_species = [&e](const json& list, auto take) {
    for (const auto& x : list)
      for (auto& cs : e.species)
        if (cs.name == x.at("name").get<std::string>()) take(x, cs);
  };
  if (j.contains("baseline") && j["baseline"].is_object() && j["baseline"].contains("species"))
    per_species(j["baseline"]["species"], [](const json& b, CompareSpecies& cs) {
      cs.baseline_cov = number_or_nan(b.at("cov"));
      cs.baseline_sd = number_or_nan(b.at("cov_sd"));
    });
  // optional blocks (results written before they existed have neither)
  auto optional_number = [](const json& o, const char* k) -> std::optional<double> {
    if (!o.contains(k) || o[k].is_null()) return std::nullopt;
    return o[k].get<double>();
  };
  if (j.contains("mixing_indices") && j["mixing_indices"].is_object())
    per_species(j["mixing_indices"].at("species"), [&](const json& m, CompareSpecies& cs) {
      cs.lacey = optional_number(m, "lacey");
      cs.danckwerts = optional_number(m, "danckwerts");
      cs.cov_over_random = optional_number(m, "cov_over_random");
    });
  if (j.contains("grid_offsets") && j["grid_offsets"].is_object())
    per_species(j["grid_offsets"].at("species"), [&](const json& g, CompareSpecies& cs) {
      cs.offset_mean = optional_number(g, "mean");
      cs.offset_min = optional_number(g, "min");
      cs.offset_max = optional_number(g, "max");
    });
  if (e.species.empty()) throw core::InputError(where, "result has no species");
  return e;
}
}  // namespace

std::vector<CompareEntry> load_compare_entries(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) throw core::InputError(where, "no such result file");
  json j;
  try {
    j = json::parse(in);
  } catch (const std::exception& e) {
    throw core::InputError(where, std::string("not valid JSON: ") + e.what());
  }
  std::vector<CompareEntry> out;
  try {
    const std::string tool = j.value("tool", "");
    const std::string input = j.value("input", "");
    if (tool == "segheap layers" && j.contains("layers")) {
      for (const auto& l : j["layers"]) {
        auto e = entry_of(l, tool, input, where);
        e.method = "particle number";
        e.label = l.value("label", "layer");
        out.push_back(e);
      }
    } else if (tool == "segheap layers" || tool == "segheap analyse") {
      auto e = entry_of(j, tool, input, where);
      e.method = tool == "segheap analyse" ? "image" : "particle number";
      e.label = tool == "segheap analyse" ? std::filesystem::path(input).stem().string() : j.value("label", "layer");
      out.push_back(e);
    } else {
      throw core::InputError(where, "not a result of segheap analyse or segheap layers");
    }
  } catch (const json::exception& e) {
    throw core::InputError(where, std::string("malformed result: ") + e.what());
  }
  return out;
}

Comparison compare(std::vector<CompareEntry> entries, const std::optional<std::string>& experiment) {
  Comparison c;
  c.entries = std::move(entries);
  if (c.entries.empty()) throw core::InputError("compare", "no results given");
  for (const auto& e : c.entries)
    for (const auto& s : e.species)
      if (std::find(c.species.begin(), c.species.end(), s.name) == c.species.end()) c.species.push_back(s.name);
  const CompareEntry* ref = &c.entries[0];
  if (experiment) {
    ref = nullptr;
    for (const auto& e : c.entries)
      if (e.label == *experiment) ref = &e;
    if (!ref) throw core::InputError("--experiment", "no result is labelled '" + *experiment + "'");
  }
  auto cov_of = [](const CompareEntry& e, const std::string& sp) -> std::optional<double> {
    for (const auto& s : e.species)
      if (s.name == sp) return s.cov;
    return std::nullopt;
  };
  auto add_ratio = [&](const CompareEntry& a, const CompareEntry& b) {
    for (const auto& sp : c.species) {
      const auto x = cov_of(a, sp), y = cov_of(b, sp);
      if (x && y && *y > 0) c.ratios.push_back({a.label + " / " + b.label, sp, *x / *y});
    }
  };
  for (const auto& e : c.entries)
    if (&e != ref) add_ratio(e, *ref);
  // middle against front, when both layers are there
  const CompareEntry *front = nullptr, *middle = nullptr;
  for (const auto& e : c.entries) {
    if (e.method != "particle number") continue;
    if (e.label.find("front") != std::string::npos) front = &e;
    if (e.label.find("mid") != std::string::npos) middle = &e;
  }
  if (front && middle && front != ref) add_ratio(*middle, *front);
  return c;
}

std::string comparison_text(const Comparison& c) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "%-22s %-16s %6s %5s", "source", "method", "bin mm", "bins");
  o << line;
  for (const auto& sp : c.species) {
    std::snprintf(line, sizeof line, "  %10s CoV (random)", sp.c_str());
    o << line;
  }
  o << "\n";
  for (const auto& e : c.entries) {
    std::snprintf(line, sizeof line, "%-22s %-16s %6g %5zu", e.label.c_str(), e.method.c_str(), e.bin_mm, e.bins_used);
    o << line;
    for (const auto& sp : c.species) {
      const CompareSpecies* s = nullptr;
      for (const auto& x : e.species)
        if (x.name == sp) s = &x;
      if (!s) std::snprintf(line, sizeof line, "  %23s", "-");
      else if (s->baseline_cov) std::snprintf(line, sizeof line, "  %14.4f (%.4f)", s->cov, *s->baseline_cov);
      else std::snprintf(line, sizeof line, "  %14.4f (  -   )", s->cov);
      o << line;
    }
    o << "\n";
  }
  o << "mixing indices (Lacey M: 0 segregated, 1 random; Danckwerts I: 1 segregated; CoV / random CoV)\n";
  std::snprintf(line, sizeof line, "%-22s %-10s %7s %11s %11s   %s\n", "source", "species", "Lacey", "Danckwerts", "CoV/random",
                "CoV over grid offsets: mean (min-max)");
  o << line;
  for (const auto& e : c.entries)
    for (const auto& s : e.species) {
      std::string range = "-";
      if (s.offset_mean && std::isfinite(*s.offset_mean))
        range = index_text(s.offset_mean) + " (" + index_text(s.offset_min) + "-" + index_text(s.offset_max) + ")";
      std::snprintf(line, sizeof line, "%-22s %-10s %7s %11s %11s   %s\n", e.label.c_str(), s.name.c_str(), index_text(s.lacey).c_str(),
                    index_text(s.danckwerts).c_str(), index_text(s.cov_over_random).c_str(), range.c_str());
      o << line;
    }
  if (!c.ratios.empty()) o << "ratios of CoV:\n";
  for (const auto& r : c.ratios) {
    std::snprintf(line, sizeof line, "  %-40s %-10s %.3f\n", r.what.c_str(), r.species.c_str(), r.value);
    o << line;
  }
  return o.str();
}

std::string comparison_csv(const Comparison& c) {
  std::ostringstream o;
  o << "label,method,tool,input,bin_mm,bins_used,species,fraction,cov,baseline_cov,baseline_cov_sd,lacey,danckwerts,"
       "cov_over_random,offset_cov_mean,offset_cov_min,offset_cov_max\n";
  auto field = [&o](const std::optional<double>& v) {
    o << ",";
    if (v) o << *v;
  };
  for (const auto& e : c.entries)
    for (const auto& s : e.species) {
      o << '"' << e.label << "\"," << e.method << "," << e.tool << ",\"" << e.input << "\"," << e.bin_mm << "," << e.bins_used
        << "," << s.name << "," << s.fraction << "," << s.cov;
      for (const auto& v : {s.baseline_cov, s.baseline_sd, s.lacey, s.danckwerts, s.cov_over_random, s.offset_mean,
                            s.offset_min, s.offset_max})
        field(v);
      o << "\n";
    }
  return o.str();
}

std::string comparison_json(const Comparison& c) {
  json j;
  j["tool"] = "segheap compare";
  j["version"] = SEGHEAP_VERSION;
  if (!core::invocation().empty()) j["command"] = core::invocation();
  j["species"] = c.species;
  j["entries"] = json::array();
  for (const auto& e : c.entries) {
    json je = {{"label", e.label}, {"method", e.method}, {"tool", e.tool}, {"input", e.input},
               {"bin_mm", e.bin_mm}, {"bins_used", e.bins_used}};
    for (const auto& s : e.species) {
      json js = {{"name", s.name}, {"fraction", s.fraction}, {"cov", s.cov}};
      if (s.baseline_cov) js["baseline"] = {{"cov", *s.baseline_cov}, {"cov_sd", *s.baseline_sd}};
      js["indices"] = {{"lacey", number_or_null(s.lacey)},
                       {"danckwerts", number_or_null(s.danckwerts)},
                       {"cov_over_random", number_or_null(s.cov_over_random)}};
      if (s.offset_mean)
        js["grid_offsets"] = {{"mean", number_or_null(s.offset_mean)}, {"min", number_or_null(s.offset_min)},
                              {"max", number_or_null(s.offset_max)}};
      je["species"].push_back(js);
    }
    j["entries"].push_back(je);
  }
  j["ratios"] = json::array();
  for (const auto& r : c.ratios) j["ratios"].push_back({{"what", r.what}, {"species", r.species}, {"value", r.value}});
  return j.dump(1) + "\n";
}

std::vector<std::filesystem::path> write_comparison(const Comparison& c, const std::filesystem::path& out_dir) {
  core::StagedOutput out(out_dir, "compare");
  out.write("comparison.csv", comparison_csv(c));
  out.write("comparison.json", comparison_json(c));
  out.write("comparison.txt", comparison_text(c));
  const auto dir = out.path("comparison.csv").parent_path();
  // one grouped-bar chart per quantity: [source][species] of what `pick` gives (NaN: none)
  auto table = [&](auto pick) {
    std::vector<std::vector<double>> t;
    for (const auto& e : c.entries) {
      std::vector<double> row;
      for (const auto& sp : c.species) {
        double v = NAN;
        for (const auto& s : e.species)
          if (s.name == sp) {
            const std::optional<double> x = pick(s);
            if (x) v = *x;
          }
        row.push_back(v);
      }
      t.push_back(row);
    }
    return t;
  };
  CovChart chart;
  chart.title = "Segregation: CoV of each species, with the random-mixture CoV of the same bins";
  chart.species = c.species;
  for (const auto& e : c.entries) chart.sources.push_back(e.label + " (" + e.method + ")");
  chart.cov = table([](const CompareSpecies& s) { return std::optional<double>(s.cov); });
  chart.baseline = table([](const CompareSpecies& s) { return s.baseline_cov; });
  chart.baseline_sd = table([](const CompareSpecies& s) { return s.baseline_sd; });
  chart.range_lo = table([](const CompareSpecies& s) { return s.offset_min; });
  chart.range_hi = table([](const CompareSpecies& s) { return s.offset_max; });
  out.path("cov.png");
  run_gnuplot(cov_chart_script(chart, "cov.png"), dir);
  // the indices, each against the value a random mixture has (1 for both)
  auto index_chart = [&](const std::string& png, const std::string& title, const std::string& y_label,
                         const std::string& reference_label, auto pick) {
    CovChart ic;
    ic.title = title;
    ic.species = c.species;
    ic.sources = chart.sources;
    ic.cov = table(pick);
    ic.y_label = y_label;
    ic.reference = 1.0;
    ic.reference_label = reference_label;
    out.path(png);
    run_gnuplot(cov_chart_script(ic, png), dir);
  };
  index_chart("lacey.png", "Lacey's mixing index M = (s0^2 - s^2) / (s0^2 - sR^2): 0 fully segregated, 1 random", "Lacey index M",
              "random mixture (M = 1)", [](const CompareSpecies& s) { return s.lacey; });
  index_chart("cov_over_random.png", "How many times random: CoV over the random-mixture CoV of the same bins",
              "CoV / random-mixture CoV", "random mixture (1)", [](const CompareSpecies& s) { return s.cov_over_random; });
  return out.commit();
}

}  // namespace report
