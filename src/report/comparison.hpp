// `segheap compare`: CoV per species from any mix of analyse and layers results, side by
// side with their random-mixture baselines (the paper's Figs. 13 and 14), and the ratios
// people ask for: each source against the experiment, middle layer against front layer.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace report {

struct CompareSpecies {
  std::string name;
  double fraction = 0, cov = 0;
  std::optional<double> baseline_cov, baseline_sd;
  std::optional<double> lacey, danckwerts, cov_over_random;  // result.json's mixing_indices
  std::optional<double> offset_mean, offset_min, offset_max;  // its grid_offsets
};

struct CompareEntry {
  std::string label, tool, input, method;  // method: "image" or "particle number"
  double bin_mm = 0;
  std::size_t bins_used = 0;
  std::vector<CompareSpecies> species;
};

// The entries of one result.json: one for an analyse result, one per layer for a layers
// result. Throws core::InputError naming the file for anything else.
std::vector<CompareEntry> load_compare_entries(const std::filesystem::path& file);

struct Ratio {
  std::string what;  // "render front / photo"
  std::string species;
  double value = 0;
};

struct Comparison {
  std::vector<CompareEntry> entries;
  std::vector<std::string> species;  // in the first entry's order, then any others
  std::vector<Ratio> ratios;
};

// experiment: the label the others are compared with (default: the first entry).
Comparison compare(std::vector<CompareEntry> entries, const std::optional<std::string>& experiment);

std::string comparison_text(const Comparison& c);
std::string comparison_csv(const Comparison& c);
std::string comparison_json(const Comparison& c);
// comparison.csv, comparison.json, comparison.txt, cov.png (CoV with its baseline and
// grid-offset range), lacey.png and cov_over_random.png (grouped bars, gnuplot); returns the files.
std::vector<std::filesystem::path> write_comparison(const Comparison& c, const std::filesystem::path& out_dir);

}  // namespace report
