#include "synth/render_truth.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/heap_mask.hpp"
#include "analysis/labels.hpp"
#include "analysis/square_bins.hpp"
#include "core/error.hpp"

namespace synth {

cv::Mat1b labels_of_render(const cv::Mat3b& image, const render::SceneFrame& frame) {
  cv::Mat1b labels(image.size(), analysis::kUnclassified);
  const auto& bg = frame.background;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image(y, x);
      if (p[2] == bg[0] && p[1] == bg[1] && p[0] == bg[2]) {
        labels(y, x) = analysis::kBackground;
        continue;
      }
      for (std::size_t s = 0; s < frame.species.size(); ++s) {
        const auto& c = frame.species[s].colour;
        if (p[2] == c[0] && p[1] == c[1] && p[0] == c[2]) {
          labels(y, x) = static_cast<std::uint8_t>(s);
          break;
        }
      }
    }
  return labels;
}

std::string render_truth_json(const render::RenderRequest& request, const render::RenderedFile& photo,
                              render::Renderer& renderer, double bin_mm, double min_coverage) {
  // the photo's own frame, drawn flat
  auto flat = request.draw;
  flat.style = render::Style::Analysis;
  const render::SceneFrame& frame = photo.frame;
  const cv::Mat1b labels = labels_of_render(renderer.draw(frame, flat), frame);
  double d_mm = 0;
  std::size_t n = 0;
  for (const auto& s : frame.species)
    if (s.diameter_mm > 0) d_mm += s.diameter_mm, ++n;
  d_mm = n ? d_mm / n : 1.0;
  const cv::Mat1b roi(labels.size(), 255);
  const cv::Mat1b heap = analysis::heap_mask(labels, roi, d_mm * frame.camera.px_per_mm);
  analysis::BinGrid grid;
  grid.bin_px = bin_mm * frame.camera.px_per_mm;
  const auto o = frame.camera.origin_px();
  grid.origin_px = {o[0], o[1]};
  std::vector<std::string> names;
  for (const auto& s : frame.species) names.push_back(s.name);
  const auto counts = analysis::count_bins(labels, heap, grid, names.size());
  // an empty box (no particle in view: a reference photo for --flat-field or --glare-reference)
  // has its corners and no bins
  const bool empty_box = cv::countNonZero(heap) == 0;
  analysis::BinStatistics stats;
  try {
    if (!empty_box) stats = analysis::bin_statistics(counts, names, min_coverage);
  } catch (const core::InputError&) {
    std::ostringstream m;
    m << "no " << bin_mm << " mm bin of the heap is covered to " << min_coverage << "; use smaller truth bins";
    throw core::InputError("--truth-bin-mm", m.str());
  }

  nlohmann::json j;
  j["what"] = "ground truth of a photo-style render: per-bin area fractions of each species, counted on the "
              "analysis-style render of the same frame (exact species pixels) inside its heap mask";
  j["source"] = request.source;
  j["view"] = render::to_string(frame.camera.view);
  j["mm_per_px"] = 1.0 / frame.camera.px_per_mm;
  if (frame.has_container)
    j["box_mm"] = {(frame.camera.x_max - frame.camera.x_min) * 1000, (frame.camera.z_max - frame.camera.z_min) * 1000};
  j["corners_px"] = nlohmann::json::array();
  for (const auto& c : photo.corners) j["corners_px"].push_back({c.x, c.y});
  j["perspective"] = request.photo.perspective > 0;
  j["photo"] = {{"light_gradient", request.photo.light_gradient}, {"blur_px", request.photo.blur_px},
                {"noise_sigma", request.photo.noise_sigma}, {"perspective", request.photo.perspective},
                {"seed", request.photo.seed}, {"bloom", request.photo.bloom}, {"bloom_px", request.photo.bloom_px},
                {"glare", request.photo.glare}, {"grey", request.photo.grey}};
  if (!request.photo.transparent.empty())
    j["photo"]["transparent"] = {{"species", request.photo.transparent}, {"opacity", request.photo.opacity}};
  j["background"] = {frame.background[0], frame.background[1], frame.background[2]};
  j["empty_box"] = empty_box;
  j["species"] = nlohmann::json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& c = frame.species[i].colour;
    nlohmann::json sp = {{"name", names[i]}, {"colour", {c[0], c[1], c[2]}}, {"diameter_mm", frame.species[i].diameter_mm}};
    if (!empty_box)
      sp.update({{"fraction", stats.species[i].fraction}, {"mean", stats.species[i].mean}, {"std", stats.species[i].std},
                 {"cov", stats.species[i].cov}});
    j["species"].push_back(sp);
  }
  j["bin_mm"] = bin_mm;
  j["min_coverage"] = min_coverage;
  j["bins"] = nlohmann::json::array();
  for (std::size_t u = 0; u < stats.used.size(); ++u) {
    const auto& b = counts[stats.used[u]];
    nlohmann::json f = nlohmann::json::array();
    for (std::size_t i = 0; i < names.size(); ++i) f.push_back(stats.fraction[i][u]);
    j["bins"].push_back({{"col", b.col}, {"row", b.row}, {"coverage", b.coverage()}, {"fractions", f}});
  }
  return j.dump(1) + "\n";
}

}  // namespace synth
