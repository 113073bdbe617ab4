// `segheap demo`: the main job end to end. First the paper's study at a quarter of its size
// from its shipped heaps (assets/studies/demo.toml: both models' settled heaps analysed,
// compared and the findings printed, in seconds) and the sphere model's heap at full scale
// (assets/studies/paper-rolling-heap.toml); then a sample photo analysed; then a small
// fresh heap (assets/scenarios/demo.toml) simulated, its angle of repose, its front and mid
// views rendered and analysed, its layers counted, and all of it compared.
// `--photo-only` analyses the sample photo alone; `--study-only` the shipped heaps alone.
// Each step runs this same executable's subcommand, so the demo prints exactly what a user
// running them by hand would see.
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis/pipeline.hpp"
#include "cli/commands.hpp"
#include "core/assets.hpp"
#include "core/error.hpp"
#include "core/invocation.hpp"
#include "core/process.hpp"
#include "report/analysis_report.hpp"
#include "report/html_report.hpp"

namespace cli {

namespace {
// Runs `segheap ARGS...` as a child with an argv (paths from --out are never shell text) and
// shows the command as a user would type it.
void step(const std::string& title, const std::vector<std::string>& args) {
  std::cout << "\n== " << title << "\n$ segheap " << core::shell_display(args) << "\n" << std::flush;
  std::vector<std::string> argv{core::self_executable().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto run = core::run_process(argv);
  if (!run.ok()) throw core::RunError("demo step failed: segheap " + core::shell_display(args));
}

// The sample photo, rectified from its four box corners; returns its result.json.
std::filesystem::path analyse_sample_photo(const std::filesystem::path& out) {
  const std::filesystem::path dir = core::sample_images_dir();
  const auto image = dir / "heap-perspective.jpg";
  const auto truth_file = dir / "heap-perspective.truth.json";
  std::ifstream in(truth_file);
  if (!in) throw core::InputError(truth_file.string(), "sample truth file missing");
  const auto truth = nlohmann::json::parse(in);
  analysis::AnalyseOptions o;
  o.image = image;
  std::vector<cv::Point2d> corners;
  for (const auto& c : truth["corners_px"]) corners.emplace_back(c[0].get<double>(), c[1].get<double>());
  o.calibration.corners = corners;
  o.calibration.box_mm = cv::Size2d(truth["box_mm"][0].get<double>(), truth["box_mm"][1].get<double>());
  o.bin_sweep_mm = {5, 10, 15, 20};
  o.unmix = analysis::UnmixMode::Labels;  // as a user should analyse a photo of two coloured species
  const auto result = analysis::analyse(o);
  report::write_analysis(result, out);
  std::cout << report::summary_text(result);
  std::cout << "  truth        ";
  for (const auto& s : truth["species"]) std::cout << s["name"].get<std::string>() << " CoV " << s["cov"].get<double>() << "   ";
  std::cout << "(from the generator's clean image)\n";
  return out / "result.json";
}
// One page for everything the demo made (the folders it wrote, in the order it wrote them).
void demo_report(const std::filesystem::path& out) {
  report::ReportOptions r;
  for (const char* f : {"study", "study-full", "photo", "compare", "analysis-front", "analysis-mid", "layers", "."})
    if (std::filesystem::exists(out / f / "study.json") || std::filesystem::exists(out / f / "result.json") ||
        std::filesystem::exists(out / f / "comparison.json"))
      r.folders.push_back(f == std::string(".") ? out : out / f);
  r.out = out / "report.html";
  r.title = "segheap demo";
  r.command_line = core::invocation();
  std::cout << "\nThe report (open it in a browser; one file, images included): "
            << std::filesystem::absolute(report::write_html_report(r)).string() << "\n";
}
}  // namespace

Action add_demo(CLI::App& app) {
  auto out = std::make_shared<std::string>("out/demo");
  auto photo_only = std::make_shared<bool>(false), study_only = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("demo", "Simulate, render, analyse and compare a small paper-style heap, and a sample photo");
  cmd->add_option("--out", *out, "output folder")->capture_default_str();
  cmd->add_flag("--photo-only", *photo_only, "only analyse the shipped sample photo (seconds instead of minutes)");
  cmd->add_flag("--study-only", *study_only, "only the study of the shipped heaps (seconds instead of minutes)");
  return [out, photo_only, study_only] {
    const std::filesystem::path o = *out;
    if (*photo_only && *study_only) throw core::InputError("--study-only", "cannot be given with --photo-only");
    if (!*photo_only) {
      std::cout << "segheap demo: the paper's study at a quarter of its size, from its shipped heaps. Two\n"
                   "models of the same TAED + BP heap (6,875 bodies in a 47.75 x 16 x 50 mm box): CLUMPED\n"
                   "(elongated and lumpy clumps of spheres) and ROLLING (single spheres whose rolling\n"
                   "friction was calibrated to the clumped heap's angle of repose). Each heap's front wall\n"
                   "is rendered and analysed like a photo, its front and middle layers counted, all in 5 mm\n"
                   "bins. CoV: how much a species' concentration varies from bin to bin (0 = evenly mixed);\n"
                   "(random): the CoV a perfectly random mixture shows on the same bins, from counting noise\n"
                   "alone. A CoV above its random value is segregation.\n";
      step("The study of the shipped heaps (how they were made: " + core::asset("heaps/README.md").string() + ")",
           {"study", core::asset("studies/demo.toml").string(), "--out", (o / "study").string(), "--quiet"});
      std::cout << "\nReading it: a ratio between two models means something only where their CoVs stand above\n"
                   "their random values and apart by more than the seeds' scatter. These heaps are 15 particle\n"
                   "diameters high and give 14-15 bins: at this size the clumped heap's front sits at its random\n"
                   "value and the sphere heap's below it, so the paper's front-wall segregation does not show yet\n"
                   "(bench/RESULTS.md: what was measured, and the paper's figures beside it).\n"
                   "Maps of both models side by side: "
                << std::filesystem::absolute(o / "study/maps.png").string() << "\n";
      std::cout << "\nAt the paper's full size the sphere model's heap is shipped too, formed to rest here (110,000\n"
                   "spheres in the paper's 191 x 200 x 16 mm box, 2.7 million steps, hours of two cores; nothing is\n"
                   "simulated now). It is analysed as the paper does, in 10 mm bins: a front CoV well above its\n"
                   "random value is the segregation at the front wall that the small heaps do not show.\n";
      step("The paper's rolling-friction heap at full scale",
           {"study", core::asset("studies/paper-rolling-heap.toml").string(), "--out", (o / "study-full").string(), "--quiet"});
      std::cout << "\nIts front view and middle layer: " << std::filesystem::absolute(o / "study-full/maps.png").string() << "\n";
      if (*study_only) {
        demo_report(o);
        std::cout << "Results in " << std::filesystem::absolute(o).string() << "/ (study/, study-full/)\n";
        return 0;
      }
      std::cout << "\n";
    }
    std::cout << "A photo-like synthetic heap (BP beige + TAED blue), taken at an angle,\n"
                 "with uneven light, noise and JPEG. segheap rectifies it from the box's four corners,\n"
                 "classifies every pixel (--unmix: a pixel on a boundary goes to the species with the larger\n"
                 "share of its colour), bins it in 10 mm squares and compares with a random mixture.\n\n";
    const auto photo = analyse_sample_photo(*photo_only ? o : o / "photo");
    if (*photo_only) {
      demo_report(o);
      std::cout << "Results in " << std::filesystem::absolute(o).string() << "/\n";
      return 0;
    }
    const std::string scenario = core::asset("scenarios/demo.toml").string();
    const std::string run = (o / "run").string(), snap = (o / "run/final.snap").string();
    // the demo heap is ~5 particle diameters high: bins of 2.5 mm (the paper's 10 mm bins
    // are ~10 diameters on a heap 100 mm high)
    const std::vector<std::string> bins{"--bin-mm", "2.5", "--min-coverage", "0.8"};
    const auto with_bins = [&bins](std::vector<std::string> args, const std::vector<std::string>& tail) {
      args.insert(args.end(), bins.begin(), bins.end());
      args.insert(args.end(), tail.begin(), tail.end());
      return args;
    };
    std::cout << "\nNow a small heap formed from scratch, so the engine is seen at work (under a minute).\n";
    step("Simulate the scaled-down experiment: 1,500 clumps poured through a funnel into a 50 x 16 mm box (under a minute)",
         {"simulate", scenario, "--out", run});
    step("Angle of repose of the settled heap", {"repose", snap});
    for (const std::string view : {"front", "mid"}) {
      const std::string img = (o / ("render-" + view + ".png")).string();
      step("Render the " + view + " view (sidecar carries the calibration)",
           {"render", snap, "--view", view, "--px-per-mm", "20", "--out", img});
      step("Analyse the " + view + " render like a photo",
           with_bins({"analyse", img}, {"--out", (o / ("analysis-" + view)).string()}));
    }
    step("Count particles in the front (0-2 mm) and middle (7-9 mm) layers",
         with_bins({"layers", snap}, {"--layer", "front:0:2", "--layer", "middle:7:9", "--out", (o / "layers").string()}));
    step("Compare everything, with the random-mixture baselines",
         {"compare", photo.string(), (o / "analysis-front/result.json").string(), (o / "analysis-mid/result.json").string(),
          (o / "layers/result.json").string(), "--label", "sample photo", "--label", "render front", "--label",
          "render mid", "--label", "front layer", "--label", "middle layer", "--experiment", "render front", "--out",
          (o / "compare").string()});
    std::cout << "\nThe comparison chart: " << std::filesystem::absolute(o / "compare/cov.png").string() << "\n";
    demo_report(o);
    std::cout << "Results in " << std::filesystem::absolute(o).string()
              << "/ (study/, study-full/, run/, render-*.png, analysis-*/, layers/, photo/, compare/)\n";
    return 0;
  };
}

}  // namespace cli
