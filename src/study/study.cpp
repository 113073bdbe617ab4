#include "study/study.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/invocation.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image_encode.hpp"
#include "analysis/image_io.hpp"
#include "core/process.hpp"
#include "core/text.hpp"
#include "scenario/scenario.hpp"
#include "scenario/variant.hpp"
#include "study/calibrate_rolling.hpp"
#include "study/heap_angle.hpp"
#include "study/replicas.hpp"
#include "study/study_file.hpp"

namespace study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw core::RunError(p.string() + ": missing");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw core::RunError(p.string() + ": unreadable (" + e.what() + ")");
  }
}

// `segheap ARGS...` as a child, its output in `log`; a failure names the step and its last line
void segheap(const std::vector<std::string>& args, const fs::path& log, const std::string& step) {
  std::vector<std::string> argv{core::self_executable().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  fs::create_directories(log.parent_path());
  const auto r = core::run_process(argv, {{}, log, log});
  if (r.ok()) return;
  const std::string last = last_line_of(log);
  throw core::RunError(step + " failed: " + (last.empty() || !r.started ? core::failure_text(r, argv[0]) : last) + " (log: " +
                       log.string() + ")");
}

// Each model's front-view map and middle-layer map per species, a row per model (Fig. 12).
void write_maps(const std::vector<std::string>& models, const std::vector<fs::path>& front_dirs,
                const std::vector<fs::path>& layer_dirs, const std::vector<std::string>& species, const std::string& middle,
                const fs::path& file) {
  constexpr int kHeight = 360;
  std::vector<cv::Mat> rows;
  int width = 0;
  for (std::size_t m = 0; m < models.size(); ++m) {
    std::vector<cv::Mat> tiles;
    auto add = [&](const fs::path& p, const std::string& caption) {
      cv::Mat3b img;
      try {
        img = analysis::load_colour_image(p);
      } catch (const core::InputError&) {
        return;  // a map that was not drawn
      }
      cv::resize(img, img, cv::Size(std::max(1, img.cols * kHeight / img.rows), kHeight), 0, 0, cv::INTER_AREA);
      cv::Mat framed(kHeight + 30, img.cols + 10, CV_8UC3, cv::Scalar(255, 255, 255));
      img.copyTo(framed(cv::Rect(5, 30, img.cols, img.rows)));
      cv::putText(framed, caption, {8, 21}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      tiles.push_back(framed);
    };
    for (const auto& s : species) add(front_dirs[m] / ("map_" + core::file_safe(s) + ".png"), models[m] + ": front view, " + s);
    for (const auto& s : species)
      add(layer_dirs[m] / ("map_" + core::file_safe(middle) + "_" + core::file_safe(s) + ".png"), models[m] + ": " + middle + " layer, " + s);
    if (tiles.empty()) continue;
    cv::Mat row;
    cv::hconcat(tiles, row);
    width = std::max(width, row.cols);
    rows.push_back(row);
  }
  if (rows.empty()) return;
  for (auto& r : rows)
    if (r.cols < width) cv::copyMakeBorder(r, r, 0, 0, 0, width - r.cols, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
  cv::Mat all;
  cv::vconcat(rows, all);
  core::write_file_atomic(file, core::encode_png(all));
}

}  // namespace

std::string models_table(const json& study) {
  std::ostringstream t;
  char line[400];
  std::vector<std::string> species;
  if (!study["models"].empty())
    for (const auto& s : study["models"].front()["front_view"]["species"]) species.push_back(s["name"]);
  std::snprintf(line, sizeof line, "  %-12s %-16s %-14s", "model", "angle", "CoV in");
  t << line;
  for (const auto& sp : species) {
    std::snprintf(line, sizeof line, " %-24s", (core::one_line(sp) + " (random)").c_str());
    t << line;
  }
  t << "\n";
  const auto value = [](const json& v, const char* f) { return v.is_number() ? fmt(f, v.get<double>()) : std::string("-"); };
  for (const auto& m : study["models"]) {
    const auto& a = m["angle_of_repose"];
    std::string angle = value(a["mean"], "%.1f");
    if (a.contains("mean_sd") && a["mean_sd"].is_number()) angle += " +-" + value(a["mean_sd"], "%.1f");
    bool first = true;
    for (const auto& [part, title] : {std::pair{"front_view", "front view"}, {"front_layer", "front layer"}, {"middle_layer", "middle layer"}}) {
      std::snprintf(line, sizeof line, "  %-12s %-16s %-14s", first ? core::one_line(m["name"]).c_str() : "",
                    first ? (angle + " deg").c_str() : "", title);
      t << line;
      first = false;
      for (const auto& sp : species) {
        std::string cell = "-", base = "-";
        for (const auto& s : m[part]["species"])
          if (s["name"] == sp) cell = value(s["cov"], "%.3f") + (s["cov_sd"].is_number() ? " +-" + value(s["cov_sd"], "%.3f") : "");
        for (const auto& s : m[part]["baseline"]["species"])
          if (s["name"] == sp) base = value(s["cov"], "%.3f");
        std::snprintf(line, sizeof line, " %-24s", (cell + " (" + base + ")").c_str());
        t << line;
      }
      t << "\n";
    }
  }
  return t.str();
}

namespace {
fs::path out_for(const StudyOptions& o, const std::string& name) {
  return o.out.empty() ? fs::path("out") / ("study-" + core::file_safe(name)) : o.out;
}
}  // namespace

fs::path study_output_folder(const StudyOptions& o) { return out_for(o, read_study(o.file).name); }

StudyResult run_study(const StudyOptions& o) {
  StudySpec spec = read_study(o.file);
  if (o.scale) {
    if (!(*o.scale > 0 && *o.scale <= 1)) throw core::InputError("--scale", "must be in (0, 1]");
    spec.scale = *o.scale;
  }
  if (o.replicas) {
    if (!(*o.replicas >= 1 && *o.replicas <= 1000)) throw core::InputError("--replicas", "must be from 1 to 1000");
    spec.replicas = *o.replicas;
  }
  const fs::path out = out_for(o, spec.name);
  const auto say = [&](const std::string& s) {
    if (o.runs.progress) o.runs.progress(s);
  };
  const auto& an = spec.analysis;
  const std::string front_layer = core::split(an.layers.front(), ':')[0], middle_layer = core::split(an.layers.back(), ':')[0];

  // each model's scenario as one file at the study's scale: what its calibration and runs start
  // from (checked here, so a bad scenario stops the study before anything runs)
  std::map<std::string, fs::path> scaled;
  std::map<std::string, std::string> texts;
  for (const auto& m : spec.models) {
    if (m.from_snapshots()) continue;
    scenario::ScenarioEdits e;
    if (spec.scale != 1) e.width_scale = spec.scale;
    texts[m.name] = scenario::self_contained_scenario(m.scenario, e);
  }
  // a study folder keeps the scenarios its heaps ran: another one (the study file, a scenario
  // or --scale changed) is refused before anything is written, unless --force
  for (const auto& m : spec.models) {
    if (m.from_snapshots()) continue;
    const auto p = out / "scenarios" / (m.name + ".toml");
    std::ifstream in(p);
    const std::string had{std::istreambuf_iterator<char>(in), {}};
    if (in && had != texts[m.name] && !o.runs.force)
      throw core::InputError(p.string(), "holds another scenario than this study now gives model " + m.name +
                                             " (the study file, its scenario or --scale changed); use another --out, or --force");
  }
  if (o.runs.before_writing) o.runs.before_writing();
  for (const auto& m : spec.models) {
    if (m.from_snapshots()) continue;
    const auto p = out / "scenarios" / (m.name + ".toml");
    fs::create_directories(p.parent_path());
    core::write_file_atomic(p, texts[m.name]);
    scaled[m.name] = p;
  }
  const auto run_dir = [&](const std::string& model, int r) {
    return out / "runs" / (spec.replicas > 1 ? model + "-r" + std::to_string(r + 1) : model);
  };
  // every model's heaps: the snapshot to analyse and the folder its analyses go in
  // (OUT/MODEL[-rN]); a model given by snapshots has one heap per snapshot
  struct Heap {
    fs::path snapshot, dir;
  };
  std::map<std::string, std::vector<Heap>> heaps;
  for (const auto& m : spec.models) {
    const int n = m.from_snapshots() ? int(m.snapshots.size()) : spec.replicas;
    for (int r = 0; r < n; ++r) {
      const std::string dir = n > 1 ? m.name + "-r" + std::to_string(r + 1) : m.name;
      heaps[m.name].push_back(m.from_snapshots() ? Heap{m.snapshots[std::size_t(r)], out / dir}
                                                 : Heap{run_dir(m.name, r) / "final.snap", out / dir});
    }
  }
  // replica r runs with the scenario's seed + r (replica 1 is the scenario as written)
  const auto plan_for = [&](const StudyModel& m, std::optional<double> mu_r) {
    std::vector<PlannedRun> plan;
    const unsigned long seed = scenario::load_scenario(scaled[m.name]).seed;
    for (int r = 0; r < spec.replicas; ++r) {
      scenario::ScenarioEdits e;
      if (r > 0) e.seed = seed + unsigned(r);
      e.rolling_friction = mu_r;
      plan.push_back({m.name + (spec.replicas > 1 ? " replica " + std::to_string(r + 1) : ""), run_dir(m.name, r),
                      scenario::self_contained_scenario(scaled[m.name], e)});
    }
    return plan;
  };
  // 1. the models that need no calibration, all their heaps side by side
  std::vector<PlannedRun> first;
  for (const auto& m : spec.models)
    if (!m.calibrate && !m.from_snapshots())
      for (auto& p : plan_for(m, std::nullopt)) first.push_back(std::move(p));
  say("heaps of the models without calibration: " + std::to_string(first.size()));
  run_all_finished(first, o.runs);
  std::map<std::string, std::vector<HeapAngle>> angles;
  const auto measure = [&](const StudyModel& m) {
    for (std::size_t r = 0; r < heaps[m.name].size(); ++r)
      angles[m.name].push_back(m.from_snapshots() ? measure_snapshot(m.snapshots[r], 0) : measure_heap(run_dir(m.name, int(r)), 0));
  };
  for (const auto& m : spec.models)
    if (!m.calibrate) measure(m);

  // 2. calibrated models in order (a target model's heaps are measured before)
  std::map<std::string, json> calibrations;
  for (const auto& m : spec.models) {
    if (!m.calibrate) continue;
    double target = 0;
    if (m.calibrate->target_deg) {
      target = *m.calibrate->target_deg;
    } else {
      std::vector<double> a;
      for (const auto& h : angles.at(*m.calibrate->target_model)) a.push_back(h.angle_deg);
      target = stat(a).mean;
    }
    say(m.name + ": calibrating rolling friction to " + fmt("%.2f", target) + " deg" +
        (m.calibrate->target_model ? " (" + *m.calibrate->target_model + "'s angle of repose)" : ""));
    RollingCalibrationOptions c;
    c.scenario = scaled[m.name];
    c.target_deg = target;
    c.values = m.calibrate->values;
    c.fit_degree = m.calibrate->fit_degree;
    c.check_run = false;  // the model's own heap at the calibrated value is the check
    c.out = out / "calibration" / m.name;
    c.runs = o.runs;
    const auto cal = calibrate_rolling(c);
    if (!cal.calibrated())
      throw core::RunError("model " + m.name + ": the calibration did not reach its target: " + cal.solution.explanation + " (" +
                           (c.out / "calibration.png").string() + ")");
    calibrations[m.name] = {{"mu_r", cal.solution.x}, {"target_angle", target}, {"fit_r2", cal.fit.r2},
                            {"folder", c.out.string()}};
    run_all_finished(plan_for(m, cal.solution.x), o.runs);
    measure(m);
  }

  // 3. every heap analysed: the front view rendered and analysed like a photo, the layers counted
  const std::string bin = fmt("%g", an.bin_mm), cover = fmt("%g", an.min_coverage), real = std::to_string(an.realisations),
                    seed = std::to_string(an.seed);
  std::map<std::string, std::vector<json>> front_views, layer_results;
  for (const auto& m : spec.models)
    for (const auto& h : heaps[m.name]) {
      const fs::path& dir = h.dir;
      const std::string snap = h.snapshot.string(), image = (dir / "front-view.png").string(), what = dir.filename().string();
      say(what + ": render, analyse, layers");
      segheap({"render", snap, "--view", "front", "--px-per-mm", fmt("%g", an.px_per_mm), "--out", image, "--quiet"},
              dir / "logs" / "render.log", what + " render");
      segheap({"analyse", image, "--bin-mm", bin, "--min-coverage", cover, "--realisations", real, "--seed", seed, "--out",
               (dir / "front-view").string()},
              dir / "logs" / "analyse.log", what + " analyse");
      std::vector<std::string> layers{"layers", snap, "--bin-mm", bin, "--min-coverage", cover, "--realisations", real, "--seed", seed,
                                      "--out", (dir / "layers").string()};
      for (const auto& l : an.layers) layers.insert(layers.end(), {"--layer", l});
      segheap(layers, dir / "logs" / "layers.log", what + " layers");
      front_views[m.name].push_back(read_json(dir / "front-view" / "result.json"));
      layer_results[m.name].push_back(read_json(dir / "layers" / "result.json"));
    }

  // 4. the experiment's photo, analysed the same way
  json experiment = nullptr;
  if (spec.experiment) {
    const auto& e = *spec.experiment;
    std::vector<std::string> args{"analyse", e.photo.string(), "--corners", e.corners, "--box-mm",
                                  fmt("%g", e.box_w_mm) + "," + fmt("%g", e.box_h_mm), "--bin-mm", bin, "--min-coverage", cover,
                                  "--realisations", real, "--seed", seed, "--out", (out / "experiment").string()};
    if (!e.unmix.empty()) args.insert(args.end(), {"--unmix", e.unmix});
    if (e.deglare) args.push_back("--deglare");
    if (!e.glare_reference.empty()) args.insert(args.end(), {"--glare-reference", e.glare_reference.string()});
    if (!e.profile.empty()) args.insert(args.end(), {"--profile", e.profile.string()});
    if (!e.grey_threshold.empty()) args.insert(args.end(), {"--grey-threshold", e.grey_threshold});
    if (!e.transparent.empty()) args.insert(args.end(), {"--transparent", e.transparent});
    if (!e.jpeg_colour.empty()) args.insert(args.end(), {"--jpeg-colour", e.jpeg_colour});
    segheap(args, out / "logs" / "experiment.log", "experiment analyse");
    const json r = read_json(out / "experiment" / "result.json");
    experiment = aggregate({r});
  }

  // 5. compare across models (replica 1 of each), and the maps side by side
  std::vector<std::string> cmp{"compare"};
  std::vector<std::string> labels;
  if (spec.experiment) cmp.push_back((out / "experiment" / "result.json").string()), labels.push_back("experiment");
  for (const auto& m : spec.models) {
    const fs::path& dir = heaps[m.name].front().dir;
    cmp.push_back((dir / "front-view" / "result.json").string());
    labels.push_back(m.name + " front view");
    cmp.push_back((dir / "layers" / "result.json").string());
    for (const auto& l : an.layers) labels.push_back(m.name + " " + core::split(l, ':')[0] + " layer");
  }
  for (const auto& l : labels) cmp.insert(cmp.end(), {"--label", l});
  cmp.insert(cmp.end(), {"--experiment", labels.front(), "--out", (out / "comparison").string()});
  segheap(cmp, out / "logs" / "compare.log", "compare");

  std::vector<std::string> species, names;
  std::vector<fs::path> fronts, layer_dirs;
  for (const auto& s : front_views[spec.models.front().name].front()["species"]) species.push_back(s["name"]);
  for (const auto& m : spec.models) {
    names.push_back(m.name);
    fronts.push_back(heaps[m.name].front().dir / "front-view");
    layer_dirs.push_back(heaps[m.name].front().dir / "layers");
  }

  // 6. study.json: per model, and the paper's claims checked
  json models = json::array();
  std::map<std::string, json> front_of, flayer_of, mlayer_of;
  for (const auto& m : spec.models) {
    std::vector<double> left, right, mean, wall;
    std::vector<json> fl, ml;
    for (const auto& h : angles[m.name]) {
      if (h.left_deg) left.push_back(*h.left_deg);
      if (h.right_deg) right.push_back(*h.right_deg);
      mean.push_back(h.angle_deg), wall.push_back(h.wall_s);
    }
    for (const auto& r : layer_results[m.name]) fl.push_back(r["layers"].front()), ml.push_back(r["layers"].back());
    front_of[m.name] = aggregate(front_views[m.name]);
    flayer_of[m.name] = aggregate(fl);
    mlayer_of[m.name] = aggregate(ml);
    double wall_sum = 0;
    for (double w : wall) wall_sum += w;
    json runs = json::array();
    for (std::size_t r = 0; r < heaps[m.name].size(); ++r)
      runs.push_back(m.from_snapshots() ? m.snapshots[r].string() : run_dir(m.name, int(r)).string());
    models.push_back({{"name", m.name},
                      {"scenario", m.from_snapshots() ? json(nullptr) : json(m.scenario.string())},
                      {m.from_snapshots() ? "snapshots" : "runs", runs},
                      {"replicas", heaps[m.name].size()},
                      {"calibration", calibrations.count(m.name) ? calibrations[m.name] : json(nullptr)},
                      {"angle_of_repose",
                       {{"left", num(stat(left).mean)}, {"right", num(stat(right).mean)}, {"mean", num(stat(mean).mean)},
                        {"mean_sd", num(stat(mean).sd)}}},
                      {"front_view", front_of[m.name]},
                      {"front_layer", flayer_of[m.name]},
                      {"middle_layer", mlayer_of[m.name]},
                      {"wall_seconds", wall_sum}});
  }
  json findings = json::array();
  auto finding = [&](const std::string& claim, double value, const std::string& paper, json holds = nullptr,
                     json beyond = nullptr) {
    findings.push_back({{"claim", claim}, {"value", num(value)}, {"paper", paper}, {"holds", holds}, {"beyond_scatter", beyond}});
  };
  for (const auto& m : spec.models) {
    if (m.reference) {
      const auto& t = *m.reference;
      for (const auto& sp : species) {
        const double r = cov_of(front_of[m.name], sp) / cov_of(front_of[t], sp);
        finding(m.name + " / " + t + " front-view CoV, " + sp, r, "~0.65 (rolling ~35 % below clumped)",
                std::isfinite(r) ? json(r < 1) : json(nullptr), beyond_scatter(front_of[m.name], front_of[t], sp));
      }
      for (const auto& sp : species) {
        const double r = cov_of(flayer_of[m.name], sp) / cov_of(flayer_of[t], sp);
        finding(m.name + " / " + t + " " + front_layer + "-layer CoV, " + sp, r, "below 1 (rolling under-predicts)",
                std::isfinite(r) ? json(r < 1) : json(nullptr), beyond_scatter(flayer_of[m.name], flayer_of[t], sp));
      }
    }
    if (calibrations.count(m.name)) {
      std::vector<double> a;
      for (const auto& h : angles[m.name]) a.push_back(h.angle_deg);
      finding(m.name + " angle of repose minus its calibration target (deg)", stat(a).mean - double(calibrations[m.name]["target_angle"]),
              "0 (calibrated to match)");
    }
  }
  // segregation at all: how many times its random-mixture CoV each CoV at the front is (a
  // CoV at or below random is counting noise, however the models compare)
  for (const auto& m : spec.models)
    for (const auto& [part, agg] : {std::pair<std::string, std::map<std::string, json>*>{"front-view", &front_of}, {front_layer + "-layer", &flayer_of}})
      for (const auto& sp : species) {
        const json& a = (*agg)[m.name];
        const double r = cov_of(a, sp) / cov_of(a, sp, "baseline");
        finding(m.name + " " + part + " CoV / random CoV, " + sp, r, "above 1 (segregated beyond counting noise)",
                std::isfinite(r) ? json(r > 1) : json(nullptr), beyond_scatter_of_baseline(a, sp));
      }
  for (const auto& m : spec.models)
    for (const auto& sp : species) {
      const double f = cov_of(flayer_of[m.name], sp), mid = cov_of(mlayer_of[m.name], sp);
      finding(m.name + " " + middle_layer + " / " + front_layer + " layer CoV, " + sp, mid / f, "~0.5",
              std::isfinite(mid / f) ? json(mid < f) : json(nullptr), beyond_scatter(mlayer_of[m.name], flayer_of[m.name], sp));
      const double base = cov_of(flayer_of[m.name], sp, "baseline");
      finding(m.name + " random CoV (" + front_layer + ") between " + front_layer + " and " + middle_layer + " CoV, " + sp,
              base, "0.14-0.15, between front and middle", std::isfinite(base) ? json(f > base && base > mid) : json(nullptr));
    }
  for (const auto& m : spec.models) {
    std::vector<double> a;
    for (const auto& h : angles[m.name]) a.push_back(h.angle_deg);
    finding(m.name + " angle of repose (deg, mean of flanks)", stat(a).mean, "36.2 TAED, 33.0 BP (single-species heaps)");
  }
  if (!experiment.is_null())
    for (const auto& m : spec.models)
      for (const auto& sp : species)
        finding(m.name + " front view / experiment CoV, " + sp, cov_of(front_of[m.name], sp) / cov_of(experiment, sp),
                "~1 clumped, ~0.65 rolling");

  json study = {{"tool", "segheap study"},
                {"version", SEGHEAP_VERSION},
                {"command", core::invocation()},
                {"file", o.file.string()},
                {"name", spec.name},
                {"scale", spec.scale},
                {"replicas", spec.replicas},
                {"analysis", {{"bin_mm", an.bin_mm}, {"min_coverage", an.min_coverage}, {"realisations", an.realisations},
                              {"px_per_mm", an.px_per_mm}, {"layers", an.layers}}},
                {"models", models},
                {"experiment", experiment},
                {"findings", findings}};
  core::StagedOutput staged(out);
  staged.write("study.json", study.dump(1) + "\n");
  write_maps(names, fronts, layer_dirs, species, middle_layer, staged.path("maps.png"));
  staged.commit();

  std::ostringstream t;
  t << models_table(study);
  t << "  " << std::string(100, '-') << "\n";
  char line[400];
  std::snprintf(line, sizeof line, "  %-64s %8s  %s\n", "finding", "value", "paper; holds = the paper's direction");
  t << line;
  for (const auto& f : findings) {
    const std::string v = f["value"].is_number() ? fmt("%.3f", f["value"].get<double>()) : "-";
    std::string h = f["holds"].is_boolean() ? (f["holds"].get<bool>() ? "; holds" : "; does not hold") : "";
    if (f["beyond_scatter"].is_boolean()) h += f["beyond_scatter"].get<bool>() ? " (beyond the seeds' scatter)" : " (within the seeds' scatter)";
    std::snprintf(line, sizeof line, "  %-64s %8s  %s%s\n", core::one_line(f["claim"]).c_str(), v.c_str(),
                  f["paper"].get<std::string>().c_str(), h.c_str());
    t << line;
  }
  return {study, t.str(), out};
}

}  // namespace study
