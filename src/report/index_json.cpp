#include "report/index_json.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/text.hpp"

namespace report {
using nlohmann::json;

json number_or_null(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(nullptr); }

std::string index_text(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", *v);
  return b;
}

json mixing_indices_json(const std::vector<analysis::MixingIndices>& indices) {
  json j;
  for (const auto& d : analysis::mixing_index_definitions()) j["definitions"][d.key] = {{"formula", d.formula}, {"source", d.source}};
  j["species"] = json::array();
  for (const auto& m : indices)
    j["species"].push_back({{"name", m.name},
                            {"variance", m.variance},
                            {"segregated_variance", number_or_null(m.segregated_variance)},
                            {"random_variance", number_or_null(m.random_variance)},
                            {"lacey", number_or_null(m.lacey)},
                            {"danckwerts", number_or_null(m.danckwerts)},
                            {"cov_over_random", number_or_null(m.cov_over_random)}});
  return j;
}

json grid_offsets_json(const analysis::GridOffsets& g) {
  json j = {{"steps", g.steps}, {"step_mm", g.step_mm}, {"bins_used_min", g.bins_min}, {"bins_used_max", g.bins_max},
            {"rule", "the grid shifted right and up by (i, j) step_mm; the spread over shifts with at least 2 bins used"}};
  j["species"] = json::array();
  for (std::size_t i = 0; i < g.species.size(); ++i) {
    const auto& s = g.species[i];
    const double anchored = g.offsets.empty() ? std::nan("") : g.offsets[0].cov[i];
    j["species"].push_back({{"name", s.name}, {"anchored", anchored}, {"mean", s.mean}, {"min", s.min}, {"max", s.max},
                            {"sd", s.sd}, {"offsets", s.offsets}});
  }
  j["offsets"] = json::array();
  for (const auto& o : g.offsets) j["offsets"].push_back({{"dx_mm", o.dx_mm}, {"dy_mm", o.dy_mm}, {"bins_used", o.bins_used}, {"cov", o.cov}});
  return j;
}

std::string indices_text(const std::vector<analysis::MixingIndices>& indices, const std::optional<analysis::GridOffsets>& g,
                         const char* indent) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%s%-10s %7s %11s %11s", indent, "species", "Lacey", "Danckwerts", "CoV/random");
  o << line;
  if (g) {
    std::snprintf(line, sizeof line, "   CoV over %d x %d grid offsets of %s mm", g->steps, g->steps, core::number_text(g->step_mm).c_str());
    o << line;
  }
  o << "\n";
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const auto& m = indices[i];
    std::snprintf(line, sizeof line, "%s%-10s %7s %11s %11s", indent, m.name.c_str(), index_text(m.lacey).c_str(),
                  index_text(m.danckwerts).c_str(), index_text(m.cov_over_random).c_str());
    o << line;
    if (g && i < g->species.size()) {
      const auto& s = g->species[i];
      if (s.offsets > 0)
        std::snprintf(line, sizeof line, "   mean %s, range %s-%s", core::cov_text(s.mean, 4).c_str(), core::cov_text(s.min, 4).c_str(),
                      core::cov_text(s.max, 4).c_str());
      else
        std::snprintf(line, sizeof line, "   no shifted grid has a covered bin");
      o << line;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace report
