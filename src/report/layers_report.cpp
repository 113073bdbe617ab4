#include "report/layers_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/invocation.hpp"
#include "core/text.hpp"
#include "report/gnuplot.hpp"
#include "report/index_json.hpp"

namespace report {

namespace {
using nlohmann::json;
// what a layer's numbers cannot say: a species in none of its bins has no CoV to speak of
std::vector<std::string> layer_warnings(const analysis::LayerResult& r) {
  std::vector<std::string> out;
  for (const auto& s : r.species)
    if (!(s.mean > 0))
      out.push_back("species " + s.name + " is in no bin of layer " + r.layer.name + ": its CoV is undefined (written as null), not a perfect mix");
  return out;
}

std::vector<analysis::MixingIndices> layer_indices(const analysis::LayerResult& r) {
  return analysis::mixing_indices(r.species, r.particles, r.baseline);
}

json layer_json(const analysis::LayerResult& r) {
  json j;
  j["label"] = r.layer.name;
  j["method"] = "particle number";
  j["layer"] = {{"name", r.layer.name}, {"from_mm", r.layer.from_mm}, {"to_mm", r.layer.to_mm}};
  j["bodies_in_layer"] = r.bodies_in_layer;
  j["bin_mm"] = r.options.bin_mm;
  j["min_coverage"] = r.options.min_coverage;
  j["bins_used"] = r.used.size();
  j["bins_touched"] = r.bins.size();
  j["species"] = json::array();
  for (const auto& s : r.species)
    j["species"].push_back({{"name", s.name}, {"fraction", s.fraction}, {"mean", s.mean}, {"std", s.std}, {"cov", s.cov}});
  double n = 0;
  for (double v : r.particles) n += v;
  j["baseline"] = {{"realisations", r.baseline.realisations}, {"seed", r.baseline.seed},
                   {"draw", analysis::to_string(r.baseline.draw)}, {"generator", r.baseline.generator},
                   {"mean_particles_per_bin", n / double(r.particles.size())}};
  for (const auto& s : r.baseline.species) j["baseline"]["species"].push_back({{"name", s.name}, {"cov", s.cov}, {"cov_sd", s.cov_sd}});
  j["mixing_indices"] = mixing_indices_json(layer_indices(r));
  if (r.grid_offsets) j["grid_offsets"] = grid_offsets_json(*r.grid_offsets);
  for (const auto& w : layer_warnings(r)) j["warnings"].push_back(w);
  return j;
}
}  // namespace

std::string layer_result_json(const analysis::LayerResult& r, const std::string& source) {
  json j = layer_json(r);
  j["tool"] = "segheap layers";
  j["version"] = SEGHEAP_VERSION;
  if (!core::invocation().empty()) j["command"] = core::invocation();
  j["input"] = source;
  return j.dump(1) + "\n";
}

std::string layers_bins_csv(const std::vector<analysis::LayerResult>& layers) {
  std::ostringstream o;
  o << "layer,col,row,x_mm,z_mm,coverage,used,bodies";
  if (!layers.empty())
    for (const auto& n : layers[0].names) o << ",n_" << n << ",C_" << n;
  o << "\n";
  for (const auto& r : layers) {
    std::vector<char> used(r.bins.size(), 0);
    for (auto k : r.used) used[k] = 1;
    for (std::size_t k = 0; k < r.bins.size(); ++k) {
      const auto& b = r.bins[k];
      const double b_mm = r.options.bin_mm;
      o << r.layer.name << "," << b.col << "," << b.row << "," << b.col * b_mm << "," << b.row * b_mm << "," << b.coverage
        << "," << int(used[k]) << "," << b.total();
      for (auto c : b.counts) o << "," << c << "," << (b.total() ? double(c) / double(b.total()) : 0.0);
      o << "\n";
    }
  }
  return o.str();
}

std::string layers_summary_text(const std::vector<analysis::LayerResult>& layers) {
  std::ostringstream o;
  char line[256];
  for (const auto& r : layers) {
    std::snprintf(line, sizeof line, "layer %-8s %4.1f-%4.1f mm: %lld bodies, %zu of %zu bins of %g mm used\n", r.layer.name.c_str(),
                  r.layer.from_mm, r.layer.to_mm, static_cast<long long>(r.bodies_in_layer), r.used.size(), r.bins.size(),
                  r.options.bin_mm);
    o << line;
    for (std::size_t i = 0; i < r.species.size(); ++i) {
      std::snprintf(line, sizeof line, "  %-10s fraction %.3f  CoV %s   random mixture %s ± %s\n", r.species[i].name.c_str(),
                    r.species[i].fraction, core::cov_text(r.species[i].cov, 4).c_str(), core::cov_text(r.baseline.species[i].cov, 4).c_str(),
                    core::cov_text(r.baseline.species[i].cov_sd, 4).c_str());
      o << line;
    }
    o << indices_text(layer_indices(r), r.grid_offsets, "  ");
    for (const auto& w : layer_warnings(r)) o << "  warning    " << core::one_line(w) << "\n";
  }
  return o.str();
}

std::vector<std::filesystem::path> write_layers(const std::vector<analysis::LayerResult>& layers,
                                                const std::filesystem::path& out_dir, const std::string& source,
                                                double box_width_mm) {
  core::StagedOutput out(out_dir, "layers");
  json all;
  all["tool"] = "segheap layers";
  all["version"] = SEGHEAP_VERSION;
  if (!core::invocation().empty()) all["command"] = core::invocation();
  all["input"] = source;
  all["layers"] = json::array();
  for (const auto& r : layers) all["layers"].push_back(layer_json(r));
  // the first layer's numbers at the top level too, so a one-layer result reads like `analyse`'s
  if (!layers.empty())
    for (const char* k : {"bin_mm", "min_coverage", "bins_used", "species", "baseline", "mixing_indices", "grid_offsets"})
      if (all["layers"][0].contains(k)) all[k] = all["layers"][0][k];
  out.write("result.json", all.dump(1) + "\n");
  for (const auto& r : layers) out.write("result_" + core::file_safe(r.layer.name) + ".json", layer_result_json(r, source));
  out.write("bins.csv", layers_bins_csv(layers));
  const auto staging = out.path("bins.csv").parent_path();
  for (const auto& r : layers)
    for (std::size_t i = 0; i < r.names.size(); ++i) {
      BinMap m;
      m.title = r.names[i] + " in the " + r.layer.name + " layer (" + std::to_string(int(r.layer.from_mm)) + "-" +
                std::to_string(int(r.layer.to_mm)) + " mm from the front wall)";
      m.colour_label = r.names[i] + " number fraction";
      m.bin_mm = r.options.bin_mm;
      for (std::size_t u = 0; u < r.used.size(); ++u) {
        m.col.push_back(r.bins[r.used[u]].col);
        m.row.push_back(r.bins[r.used[u]].row);
        m.value.push_back(r.fraction[i][u]);
      }
      for (std::size_t c = 0; c < r.surface_mm.size(); ++c) {
        m.surface_x_mm.push_back((c + 0.5) * r.column_mm);
        m.surface_z_mm.push_back(r.surface_mm[c]);
      }
      m.width_mm = box_width_mm;
      double top = 0;
      for (double v : r.surface_mm) top = std::max(top, v);
      m.height_mm = std::ceil(top / r.options.bin_mm + 0.5) * r.options.bin_mm;
      const std::string name = "map_" + core::file_safe(r.layer.name) + "_" + core::file_safe(r.names[i]) + ".png";
      out.path(name);  // registers the file; gnuplot writes it in the staging folder
      run_gnuplot(bin_map_script(m, name), staging);
    }
  return out.commit();
}

}  // namespace report
