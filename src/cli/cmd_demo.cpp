// `segheap demo`: the main job end to end on a shipped sample photo.
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis/pipeline.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "report/analysis_report.hpp"

namespace cli {

Action add_demo(CLI::App& app) {
  auto out = std::make_shared<std::string>("out/demo");
  auto* cmd = app.add_subcommand("demo", "Analyse a shipped sample heap photo end to end and say where the results are");
  cmd->add_option("--out", *out, "output folder")->capture_default_str();
  return [out] {
    const std::filesystem::path dir = std::filesystem::path(SEGHEAP_SOURCE_DIR) / "sample_images";
    const auto image = dir / "heap-perspective.jpg";
    const auto truth_file = dir / "heap-perspective.truth.json";
    std::ifstream in(truth_file);
    if (!in) throw core::InputError(truth_file.string(), "sample truth file missing");
    const auto truth = nlohmann::json::parse(in);
    std::cout << "segheap demo: a photo-like synthetic heap (BP beige + TAED blue), taken at an angle,\n"
                 "with uneven light, noise and JPEG. segheap rectifies it from the box's four corners,\n"
                 "classifies every pixel, bins it in 10 mm squares and compares with a random mixture.\n\n";
    analysis::AnalyseOptions o;
    o.image = image;
    std::vector<cv::Point2d> corners;
    for (const auto& c : truth["corners_px"]) corners.emplace_back(c[0].get<double>(), c[1].get<double>());
    o.calibration.corners = corners;
    o.calibration.box_mm = cv::Size2d(truth["box_mm"][0].get<double>(), truth["box_mm"][1].get<double>());
    o.bin_sweep_mm = {5, 10, 15, 20};
    const auto result = analysis::analyse(o);
    const auto files = report::write_analysis(result, *out);
    std::cout << report::summary_text(result);
    std::cout << "  truth        ";
    for (const auto& s : truth["species"]) std::cout << s["name"].get<std::string>() << " CoV " << s["cov"].get<double>() << "   ";
    std::cout << "(from the generator's clean image)\n\n";
    std::cout << "Results in " << std::filesystem::absolute(*out).string() << "/:\n";
    for (const auto& f : files) std::cout << "  " << f.filename().string() << "\n";
    return 0;
  };
}

}  // namespace cli
