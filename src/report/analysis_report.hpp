// The outputs of `segheap analyse`: result.json (DESIGN.md schema), bins.csv, sweep.csv,
// the classification overlay, one concentration map per species, and a terminal summary.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/pipeline.hpp"

namespace report {

std::string result_json(const analysis::AnalysisResult& r);
std::string bins_csv(const analysis::AnalysisResult& r);
std::string sweep_csv(const analysis::AnalysisResult& r);
std::string summary_text(const analysis::AnalysisResult& r);

// Writes every output into out_dir through a staging folder (nothing partial is left on
// failure). The profile is written too when it was found automatically, for reuse.
std::vector<std::filesystem::path> write_analysis(const analysis::AnalysisResult& r,
                                                  const std::filesystem::path& out_dir);

}  // namespace report
