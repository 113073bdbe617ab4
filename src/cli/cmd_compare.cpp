// `segheap compare RESULT.json...`: the side-by-side table and chart of CoV per species.
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "report/html_report.hpp"
#include "report/comparison.hpp"

namespace cli {

namespace {
struct CompareArgs {
  std::vector<std::string> results, labels;
  std::string out = "out/compare", experiment;
};
}  // namespace

Action add_compare(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare", "Tabulate and chart CoV per species from analyse and layers results, with baselines");
  cmd->add_option("RESULT", a->results, "result.json of segheap analyse or segheap layers (a layers result gives one entry per layer)")
      ->required();
  cmd->add_option("--label", a->labels, "a label per entry, in order (default: image name or layer name)");
  cmd->add_option("--experiment", a->experiment, "label of the entry the others are compared with (default: the first)");
  cmd->add_option("--out", a->out, "output folder")->capture_default_str();
  return [a] {
    std::vector<report::CompareEntry> entries;
    for (const auto& r : a->results)
      for (auto& e : report::load_compare_entries(r)) entries.push_back(e);
    if (!a->labels.empty()) {
      if (a->labels.size() != entries.size())
        throw core::InputError("--label", std::to_string(a->labels.size()) + " labels for " + std::to_string(entries.size()) +
                                              " entries (a layers result gives one per layer)");
      for (std::size_t i = 0; i < entries.size(); ++i) entries[i].label = a->labels[i];
    }
    const auto c = report::compare(entries, a->experiment.empty() ? std::nullopt : std::optional<std::string>(a->experiment));
    const auto files = report::write_comparison(c, a->out);
    std::vector<std::filesystem::path> sources;
    for (const auto& r : a->results) sources.push_back(std::filesystem::path(r).parent_path().empty() ? "." : std::filesystem::path(r).parent_path());
    const auto page = report::write_folder_report(a->out, sources);
    std::cout << report::comparison_text(c);
    std::cout << "Chart: " << std::filesystem::absolute(std::filesystem::path(a->out) / "cov.png").string() << "\n";
    std::cout << "Report: " << std::filesystem::absolute(page).string() << "\n";
    return 0;
  };
}

}  // namespace cli
