#include "report/analysis_report.hpp"

#include <cmath>
#include <cstdio>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/invocation.hpp"
#include "core/text.hpp"
#include "core/error.hpp"
#include "core/image_encode.hpp"
#include "report/concentration_map.hpp"
#include "report/index_json.hpp"

namespace report {
namespace {

using nlohmann::json;

json baseline_json(const analysis::BinSizeResult& b) {
  if (!b.baseline) return nullptr;
  json j = {{"realisations", b.baseline->realisations},
            {"seed", b.baseline->seed},
            {"draw", analysis::to_string(b.baseline->draw)},
            {"generator", b.baseline->generator}};
  double n = 0;
  for (double v : b.particles) n += v;
  j["mean_particles_per_bin"] = b.particles.empty() ? 0.0 : n / double(b.particles.size());
  for (const auto& s : b.baseline->species) j["species"].push_back({{"name", s.name}, {"cov", s.cov}, {"cov_sd", s.cov_sd}});
  return j;
}

json species_json(const analysis::BinSizeResult& b) {
  json arr = json::array();
  for (const auto& s : b.stats.species)
    arr.push_back({{"name", s.name}, {"fraction", s.fraction}, {"mean", s.mean}, {"std", s.std}, {"cov", s.cov}});
  return arr;
}

std::vector<analysis::MixingIndices> indices_of(const analysis::BinSizeResult& b) {
  return analysis::mixing_indices(b.stats.species, b.particles, b.baseline);
}

json flank_json(const std::optional<analysis::FlankFit>& f) {
  if (!f) return nullptr;
  return {{"angle_deg", f->angle_deg}, {"r2", f->r2}, {"points", f->points}, {"from_mm", f->from_mm}, {"to_mm", f->to_mm}};
}

std::string png(const cv::Mat& img) {
  return core::encode_png(img);
}

}  // namespace

std::string result_json(const analysis::AnalysisResult& r) {
  const auto& cal = r.calibration;
  json j;
  j["tool"] = "segheap analyse";
  j["version"] = SEGHEAP_VERSION;
  if (!core::invocation().empty()) j["command"] = core::invocation();
  j["input"] = r.input;
  j["image_px"] = {r.input_size.width, r.input_size.height};
  j["calibration"] = {{"method", cal.method},
                      {"mm_per_px", cal.mm_per_px},
                      {"origin_px", {cal.origin_px.x, cal.origin_px.y}},
                      {"roi", cal.roi_description}};
  if (cal.box_mm) j["calibration"]["box_mm"] = {cal.box_mm->width, cal.box_mm->height};
  if (r.found_box) {
    json corners = json::array();
    for (const auto& c : r.found_box->corners) corners.push_back({c.x, c.y});
    j["calibration"]["corners_found"] = {{"corners_px", corners},
                                         {"corners", r.found_box->text()},
                                         {"side_rms_px", r.found_box->side_rms_px},
                                         {"fill", r.found_box->fill},
                                         {"order", "bottom-left, bottom-right, top-right, top-left"}};
  }
  if (r.jpeg_colour) {
    const bool guided = r.jpeg_upsampling == analysis::JpegColourUpsampling::guided;
    j["jpeg_colour"] = {{"sampling", r.jpeg_colour->sampling()},
                        {"quality", r.jpeg_colour->quality},
                        {"upsampling", guided ? "guided" : "libjpeg"},
                        {"method", guided ? "each pixel's colour from its nearest colour samples with libjpeg's triangle weights, each "
                                            "multiplied by exp(-d^2 / (2 x 8^2)), d the gap in grey levels between the pixel's "
                                            "brightness and the mean brightness of the pixels the sample covers (joint bilateral "
                                            "upsampling, Kopf et al., ACM Trans. Graph. 26 (2007) 96)"
                                          : "libjpeg's upsampling: each pixel's colour from its nearest colour samples with fixed "
                                            "triangle weights (3/4, 1/4 across and down)"}};
  }
  j["profile"] = {{"source", r.profile_source}, {"name", r.profile.name},
                  {"rejection_distance", r.profile.rejection_distance}};
  const auto& lc = r.label_counts;
  const double roi = double(std::max<std::int64_t>(lc.roi_px, 1));
  j["pixels"] = {{"roi", lc.roi_px},
                 {"heap", r.heap_px},
                 {"background", lc.background_px},
                 {"unclassified", lc.unclassified_px},
                 {"unclassified_fraction", lc.unclassified_px / roi}};
  for (std::size_t i = 0; i < lc.species_px.size(); ++i) j["pixels"]["species"][r.profile.species[i].name] = lc.species_px[i];
  if (r.unmix) {
    const bool shares = r.unmix->mode == analysis::UnmixMode::Shares;
    j["unmix"] = {{"mode", analysis::to_string(r.unmix->mode)},
                  {"unmixed_px", r.unmix->unmixed_px},
                  {"relabelled_px", r.unmix->relabelled_px},
                  {"method", shares ? "each heap pixel not classified as backing, v - K = s1 (A - K) + s2 (B - K) (A, B the "
                                      "species' first profile colours, K the first background colour, least squares), "
                                      "counts s1 / (s1 + s2) to the first species and the rest to the second in every bin, "
                                      "which keeps each species' area through blur, resampling and JPEG colour subsampling; "
                                      "pixels with s1 + s2 < 0.2 or off the two colours' plane by more than a quarter of "
                                      "|v - K| count whole to their class, given by the larger share of v = s1 A + s2 B "
                                      "(labels, overlay.png)"
                                    : "each heap pixel v = s1 A + s2 B (A, B the species' first profile colours, least squares) "
                                      "goes to the species with the larger share; pixels with s1 + s2 < 0.2 or off the two "
                                      "colours' plane by more than a quarter of |v| keep their class"}};
    if (shares) j["unmix"]["shared_px"] = r.unmix->shared_px;
  }
  if (r.transparent) {
    const analysis::TransparentSplit& t = *r.transparent;
    j["transparent"] = {{"species", t.species},
                        {"threshold", t.threshold},
                        {"method", t.method},
                        {"rule", "a heap pixel whose share of " + t.species + "'s colour, s / (s1 + s2) of v = s1 A + s2 B, is at "
                                 "least the threshold is " + t.species + " (a see-through particle shows its own colour at "
                                 "every pixel, an opaque one none of it), and counts to it whole with unmix shares"},
                        {"split_px", t.split_px},
                        {"relabelled_px", t.relabelled_px}};
    if (!t.given) j["transparent"]["smoothings"] = t.smoothings;
  }
  if (r.grey_split) {
    const analysis::GreySplit& g = *r.grey_split;
    j["grey_split"] = {{"threshold", g.threshold},
                       {"light", r.profile.species[g.light].name},
                       {"dark", r.profile.species[g.dark].name},
                       {"method", g.method},
                       {"split_px", g.split_px},
                       {"relabelled_px", g.relabelled_px}};
    if (g.gain > 0) j["grey_split"]["two_group_gain"] = g.gain;
  }
  if (r.glare)
    j["glare"] = {{"veil_from", r.glare->source},
                  {"max_share", r.glare->max_share},
                  {"mean_share", r.glare->mean_share},
                  {"method", "a reflection on the wall as a white veil v = (1 - w) u + 255 w, w the share read where the backing "
                             "shows, against the background's darkest channel; each pixel given u = (v - 255 w) / (1 - w)"}};
  j["bin_mm"] = r.main.bin_mm;
  j["min_coverage"] = r.main.stats.min_coverage;
  j["bins_used"] = r.main.stats.used.size();
  j["bins_touched"] = r.main.counts.size();
  j["species"] = species_json(r.main);
  j["baseline"] = baseline_json(r.main);
  j["mixing_indices"] = mixing_indices_json(indices_of(r.main));
  if (r.grid_offsets) j["grid_offsets"] = grid_offsets_json(*r.grid_offsets);
  if (!r.baseline_note.empty()) j["baseline_note"] = r.baseline_note;
  if (!r.warnings.empty()) j["warnings"] = r.warnings;
  j["angle_of_repose"] = {{"left", flank_json(r.repose.left)},
                          {"right", flank_json(r.repose.right)},
                          {"peak_x_mm", r.repose.peak_x_mm},
                          {"peak_height_mm", r.repose.peak_height_mm},
                          {"method", "line fit to the heap mask's top edge, 15-80 % of the way from each wall to the peak"}};
  for (const auto& s : r.sweep)
    j["bin_sweep"].push_back({{"bin_mm", s.bin_mm}, {"bins_used", s.stats.used.size()}, {"species", species_json(s)},
                              {"baseline", baseline_json(s)}, {"mixing_indices", mixing_indices_json(indices_of(s))}});
  return j.dump(2) + "\n";
}

namespace {

// whole pixels as integers; pixels split by their colour shares to 1/100 of a pixel
std::string pixel_count_text(double px) {
  char text[32];
  if (px == std::floor(px)) std::snprintf(text, sizeof text, "%.0f", px);
  else std::snprintf(text, sizeof text, "%.2f", px);
  return text;
}

}  // namespace

std::string bins_csv(const analysis::AnalysisResult& r) {
  const auto& m = r.main;
  std::ostringstream o;
  o << "col,row,x0_mm,z0_mm,bin_mm,coverage,used,heap_px,unclassified_px";
  for (const auto& s : r.profile.species) o << "," << s.name << "_px";
  for (const auto& s : r.profile.species) o << "," << s.name << "_fraction";
  o << ",particles\n";
  std::size_t u = 0;
  for (std::size_t k = 0; k < m.counts.size(); ++k) {
    const auto& b = m.counts[k];
    const bool used = u < m.stats.used.size() && m.stats.used[u] == k;
    double sum = 0;
    for (auto v : b.species_px) sum += v;
    o << b.col << "," << b.row << "," << b.col * m.bin_mm << "," << b.row * m.bin_mm << "," << m.bin_mm << ","
      << b.coverage() << "," << (used ? 1 : 0) << "," << b.heap_px << "," << b.unclassified_px;
    for (auto v : b.species_px) o << "," << pixel_count_text(v);
    for (auto v : b.species_px) o << "," << (sum ? v / sum : 0.0);
    o << ",";
    if (used && !m.particles.empty()) o << m.particles[u];
    o << "\n";
    if (used) ++u;
  }
  return o.str();
}

std::string sweep_csv(const analysis::AnalysisResult& r) {
  std::ostringstream o;
  o << "bin_mm,bins_used,species,fraction,cov,baseline_cov,baseline_cov_sd\n";
  for (const auto& s : r.sweep)
    for (std::size_t i = 0; i < s.stats.species.size(); ++i) {
      o << s.bin_mm << "," << s.stats.used.size() << "," << s.stats.species[i].name << "," << s.stats.species[i].fraction
        << "," << s.stats.species[i].cov << ",";
      if (s.baseline) o << s.baseline->species[i].cov << "," << s.baseline->species[i].cov_sd;
      else o << ",";
      o << "\n";
    }
  return o.str();
}

std::string summary_text(const analysis::AnalysisResult& r) {
  const auto& m = r.main;
  std::ostringstream o;
  char line[256];
  o << "segheap analyse  " << r.input << "\n";
  std::snprintf(line, sizeof line, "  calibration  %s, %.4g mm/px, ROI: %s\n", r.calibration.method.c_str(),
                r.calibration.mm_per_px, r.calibration.roi_description.c_str());
  o << line;
  if (r.found_box) o << "  corners      found: " << r.found_box->text() << "  (reuse: --corners \"" << r.found_box->text() << "\")\n";
  std::snprintf(line, sizeof line, "  profile      %s   unclassified %.1f %% of ROI\n", r.profile_source.c_str(),
                100.0 * r.label_counts.unclassified_px / double(std::max<std::int64_t>(r.label_counts.roi_px, 1)));
  o << line;
  if (r.unmix) {
    const double heap = double(std::max<std::int64_t>(r.heap_px, 1));
    if (r.unmix->mode == analysis::UnmixMode::Shares)
      std::snprintf(line, sizeof line, "  unmix        shares: %.1f %% of the heap's pixels counted by their colour shares\n",
                    100.0 * double(r.unmix->shared_px) / heap);
    else
      std::snprintf(line, sizeof line, "  unmix        %.1f %% of the heap's pixels relabelled by their colour shares\n",
                    100.0 * double(r.unmix->relabelled_px) / heap);
    o << line;
  }
  if (r.transparent) {
    const analysis::TransparentSplit& t = *r.transparent;
    std::snprintf(line, sizeof line, "  transparent  %s where its colour's share is at least %.3f (%s); %.1f %% of the heap's pixels relabelled\n",
                  t.species.c_str(), t.threshold, t.given ? "given" : "the valley of the heap's shares",
                  100.0 * double(t.relabelled_px) / double(std::max<std::int64_t>(r.heap_px, 1)));
    o << line;
  }
  if (r.grey_split) {
    const analysis::GreySplit& g = *r.grey_split;
    std::snprintf(line, sizeof line, "  grey split   %s above grey level %d, %s at or below (%s); %.1f %% of the heap's pixels relabelled\n",
                  r.profile.species[g.light].name.c_str(), g.threshold, r.profile.species[g.dark].name.c_str(),
                  g.gain > 0 ? "the photo's minimum-error threshold" : "--grey-threshold",
                  100.0 * double(g.relabelled_px) / double(std::max<std::int64_t>(r.heap_px, 1)));
    o << line;
  }
  std::snprintf(line, sizeof line, "  bins         %g mm, %zu used of %zu touched (coverage >= %g)\n", m.bin_mm,
                m.stats.used.size(), m.counts.size(), m.stats.min_coverage);
  o << line;
  o << "  species      fraction   mean     CoV     random-mixture CoV\n";
  for (std::size_t i = 0; i < m.stats.species.size(); ++i) {
    const auto& s = m.stats.species[i];
    std::string base = "-";
    if (m.baseline) {
      char b[64];
      std::snprintf(b, sizeof b, "%s ± %s", core::cov_text(m.baseline->species[i].cov).c_str(),
                    core::cov_text(m.baseline->species[i].cov_sd).c_str());
      base = b;
    }
    std::snprintf(line, sizeof line, "  %-12s %7.3f  %7.3f  %7s   %s\n", s.name.c_str(), s.fraction, s.mean,
                  core::cov_text(s.cov).c_str(), base.c_str());
    o << line;
  }
  o << indices_text(indices_of(m), r.grid_offsets, "  ");
  if (!r.baseline_note.empty()) o << "  " << r.baseline_note << "\n";
  for (const auto& w : r.warnings) o << "  warning      " << w << "\n";
  auto angle = [](const std::optional<analysis::FlankFit>& f) {
    char b[32];
    if (!f) return std::string("-");
    std::snprintf(b, sizeof b, "%.1f°", f->angle_deg);
    return std::string(b);
  };
  o << "  repose       left " << angle(r.repose.left) << ", right " << angle(r.repose.right) << "\n";
  return o.str();
}

std::vector<std::filesystem::path> write_analysis(const analysis::AnalysisResult& r, const std::filesystem::path& out_dir) {
  core::StagedOutput out(out_dir, "analyse");
  out.write("result.json", result_json(r));
  out.write("bins.csv", bins_csv(r));
  if (!r.sweep.empty()) out.write("sweep.csv", sweep_csv(r));
  // the overlay, the largest picture, is painted and encoded beside the others
  auto overlay = std::async(std::launch::async, [&r] { return png(classification_overlay(r)); });
  if (r.found_box) out.write("corners.png", png(found_corners_picture(r)));
  for (std::size_t i = 0; i < r.profile.species.size(); ++i)
    out.write("map_" + core::file_safe(r.profile.species[i].name) + ".png", png(concentration_map(r, i)));
  out.write("overlay.png", overlay.get());
  if (r.profile.name == "auto") out.write("profile.toml", r.profile.to_toml());
  return out.commit();
}

}  // namespace report
