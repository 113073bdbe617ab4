// `segheap layers` outputs: OUT/result.json (every layer), OUT/LAYER/result.json (one layer,
// in the same schema as `analyse`), OUT/bins.csv and a concentration map PNG per layer and
// species.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/layer_bins.hpp"

namespace report {

// One layer in DESIGN.md's result schema (bin_mm, bins_used, species, baseline, ...).
std::string layer_result_json(const analysis::LayerResult& r, const std::string& source);
std::string layers_bins_csv(const std::vector<analysis::LayerResult>& layers);
std::string layers_summary_text(const std::vector<analysis::LayerResult>& layers);
// Writes the set atomically (staged); returns the files written.
std::vector<std::filesystem::path> write_layers(const std::vector<analysis::LayerResult>& layers,
                                                const std::filesystem::path& out_dir, const std::string& source,
                                                double box_width_mm);

}  // namespace report
