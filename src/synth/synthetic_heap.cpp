#include "synth/synthetic_heap.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "analysis/labels.hpp"
#include "analysis/square_bins.hpp"

namespace synth {
namespace {

constexpr analysis::Rgb kBackdrop{22, 22, 26};   // dark cloth behind the box
constexpr analysis::Rgb kGap{40, 37, 34};        // shadow between particles
constexpr analysis::Rgb kFrame{150, 152, 158};   // the box's wall edges
constexpr analysis::Rgb kTable{190, 186, 178};   // what lies around the box

cv::Vec3f bgrf(const analysis::Rgb& c) { return {float(c[2]), float(c[1]), float(c[0])}; }

// probability that a disc at (x, z) in mm is species B
double p_blue(const HeapPhotoSpec& s, double x, double z) {
  const double peak_x = s.peak_x_frac * s.box_w_mm;
  switch (s.segregation) {
    case Segregation::Mixed:
      return s.blue_fraction;
    case Segregation::Corners: {
      // B collects towards the foot of both flanks, A near the peak (as granules that roll
      // further do)
      const double u = std::abs(x - peak_x) / std::max(peak_x, s.box_w_mm - peak_x);
      return std::clamp(s.blue_fraction + s.strength * (2 * u - 1) - 0.3 * s.strength * (z / s.peak_h_mm - 0.3), 0.0, 1.0);
    }
    case Segregation::Layered:
      return std::clamp(s.blue_fraction + s.strength * (1 - 2 * z / s.peak_h_mm), 0.0, 1.0);
  }
  return s.blue_fraction;
}

}  // namespace

double HeapPhoto::heap_height_mm(double x) const {
  const double peak_x = spec.peak_x_frac * spec.box_w_mm;
  return std::clamp(spec.peak_h_mm - std::tan(spec.angle_deg * M_PI / 180) * std::abs(x - peak_x), 0.0, spec.box_h_mm);
}

HeapPhoto make_heap_photo(const HeapPhotoSpec& s) {
  HeapPhoto out;
  out.spec = s;
  const double ppm = s.px_per_mm;
  out.mm_per_px = 1.0 / ppm;
  const int iw = static_cast<int>(std::lround(s.box_w_mm * ppm)), ih = static_cast<int>(std::lround(s.box_h_mm * ppm));
  const int fr = static_cast<int>(std::lround(s.frame_mm * ppm));
  const int margin = fr + static_cast<int>(std::lround(6 * ppm));
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss(0, 1);

  // interior canvas in float BGR; labels of interior pixels
  cv::Mat3f interior(ih, iw, bgrf(kBackdrop));
  out.truth = cv::Mat1b(ih, iw, analysis::kBackground);
  // dense disc bed: jittered hexagonal lattice, random drawing order
  struct Disc {
    double x, z, r;
    int species;
    float tint;
  };
  std::vector<Disc> discs;
  const double d = s.particle_mm, dx = 0.9 * d, dz = dx * std::sqrt(3.0) / 2;
  for (int row = 0; row * dz < s.box_h_mm; ++row)
    for (int col = 0; col * dx < s.box_w_mm + d; ++col) {
      const double x = col * dx + (row % 2 ? dx / 2 : 0) + 0.15 * d * gauss(rng);
      const double z = row * dz + 0.5 * d * 0.9 + 0.15 * d * gauss(rng);
      const double r = 0.5 * d * (1 + 0.1 * gauss(rng));
      if (x < -r || x > s.box_w_mm + r || z > out.heap_height_mm(x) - 0.2 * r) continue;
      discs.push_back({x, z, r, uni(rng) < p_blue(s, x, z) ? 1 : 0, float(1 + 0.06 * gauss(rng))});
    }
  std::shuffle(discs.begin(), discs.end(), rng);
  // gaps first: the bed behind the discs is shadowed, not the backdrop
  for (int y = 0; y < ih; ++y)
    for (int x = 0; x < iw; ++x)
      if ((ih - y - 0.5) / ppm < out.heap_height_mm((x + 0.5) / ppm) - 0.5 * d) interior(y, x) = bgrf(kGap);
  for (const auto& disc : discs) {
    const cv::Vec3f base = bgrf(disc.species ? s.colour_b : s.colour_a) * disc.tint;
    const double cx = disc.x * ppm, cy = ih - disc.z * ppm, rp = disc.r * ppm;
    const int x0 = std::max(0, int(cx - rp - 1)), x1 = std::min(iw - 1, int(cx + rp + 1));
    const int y0 = std::max(0, int(cy - rp - 1)), y1 = std::min(ih - 1, int(cy + rp + 1));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        // 2x2 supersampling for the photo, pixel centre for the truth
        int inside = 0;
        for (int sy = 0; sy < 2; ++sy)
          for (int sx = 0; sx < 2; ++sx) {
            const double px = x + 0.25 + 0.5 * sx - cx, py = y + 0.25 + 0.5 * sy - cy;
            inside += px * px + py * py <= rp * rp;
          }
        const double qx = x + 0.5 - cx, qy = y + 0.5 - cy, q2 = (qx * qx + qy * qy) / (rp * rp);
        if (q2 <= 1) out.truth(y, x) = static_cast<std::uint8_t>(disc.species);
        if (!inside) continue;
        // a rounded particle: darker towards its rim
        const float shade = float(0.78 + 0.22 * std::sqrt(std::max(0.0, 1 - std::min(q2, 1.0))));
        const float a = inside / 4.f;
        interior(y, x) = interior(y, x) * (1 - a) + base * shade * a;
      }
  }

  // the whole photo: table, frame, interior
  cv::Mat3f photo(ih + 2 * margin, iw + 2 * margin, bgrf(kTable));
  cv::rectangle(photo, cv::Rect(margin - fr, margin - fr, iw + 2 * fr, ih + 2 * fr), cv::Scalar(bgrf(kFrame)), cv::FILLED);
  interior.copyTo(photo(cv::Rect(margin, margin, iw, ih)));
  if (s.light_gradient > 0)
    for (int y = 0; y < photo.rows; ++y)
      for (int x = 0; x < photo.cols; ++x) {
        const double u = double(x) / photo.cols, v = double(y) / photo.rows;
        photo(y, x) *= float(1 - s.light_gradient * (0.7 * u + 0.3 * (1 - v)));
      }
  if (s.noise_sigma > 0) {
    cv::Mat3f noise(photo.size());
    cv::RNG cvrng(static_cast<std::uint64_t>(s.seed) * 7919 + 13);
    cvrng.fill(noise, cv::RNG::NORMAL, 0, s.noise_sigma);
    photo += noise;
  }
  cv::Mat3b img;
  photo.convertTo(img, CV_8U);
  const cv::Point2d o(margin, margin + ih);
  out.corners = {o, {o.x + iw, o.y}, {o.x + iw, o.y - ih}, {o.x, o.y - ih}};
  out.origin_px = o;
  if (s.perspective > 0) {
    // a camera slightly off-axis: move the photo's corners, keep the whole box in view
    const double p = s.perspective;
    const cv::Size sz = img.size();
    std::vector<cv::Point2f> src = {{0, float(sz.height)}, {float(sz.width), float(sz.height)}, {float(sz.width), 0}, {0, 0}};
    std::vector<cv::Point2f> dst = {{float(p * 0.6 * sz.width), float(sz.height * (1 - 0.2 * p))},
                                    {float(sz.width * (1 - 0.2 * p)), float(sz.height)},
                                    {float(sz.width), float(p * 0.8 * sz.height)},
                                    {float(p * 1.0 * sz.width), float(p * 0.3 * sz.height)}};
    const cv::Mat h = cv::getPerspectiveTransform(src, dst);
    cv::Mat3b warped;
    cv::warpPerspective(img, warped, h, sz, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(bgrf(kTable)));
    img = warped;
    cv::perspectiveTransform(out.corners, out.corners, h);
  }
  out.image = img;
  return out;
}

std::string truth_json(const HeapPhoto& photo, double bin_mm, double min_coverage, const std::string& command) {
  const auto& s = photo.spec;
  const cv::Mat1b& t = photo.truth;
  cv::Mat1b heap(t.size(), 0);
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x)
      if ((t.rows - y - 0.5) * photo.mm_per_px < photo.heap_height_mm((x + 0.5) * photo.mm_per_px)) heap(y, x) = 255;
  analysis::BinGrid grid;
  grid.bin_px = bin_mm / photo.mm_per_px;
  grid.origin_px = {0.0, double(t.rows)};
  const auto counts = analysis::count_bins(t, heap, grid, 2);
  const auto stats = analysis::bin_statistics(counts, {s.names[0], s.names[1]}, min_coverage);
  nlohmann::json j;
  j["command"] = command;
  j["what"] = "ground truth of a synthetic heap photo: per-bin area fractions of each species, counted on the "
              "generator's clean label image (before light, noise, JPEG and perspective) inside the analytic heap outline";
  j["box_mm"] = {s.box_w_mm, s.box_h_mm};
  j["mm_per_px"] = photo.mm_per_px;
  j["corners_px"] = nlohmann::json::array();
  for (const auto& c : photo.corners) j["corners_px"].push_back({c.x, c.y});
  j["perspective"] = s.perspective > 0;
  j["species"] = nlohmann::json::array();
  const analysis::Rgb cols[2] = {s.colour_a, s.colour_b};
  for (int i = 0; i < 2; ++i)
    j["species"].push_back({{"name", s.names[i]},
                            {"colour", {cols[i][0], cols[i][1], cols[i][2]}},
                            {"fraction", stats.species[i].fraction},
                            {"mean", stats.species[i].mean},
                            {"std", stats.species[i].std},
                            {"cov", stats.species[i].cov}});
  j["bin_mm"] = bin_mm;
  j["min_coverage"] = min_coverage;
  j["angle_of_repose_deg"] = s.angle_deg;
  j["bins"] = nlohmann::json::array();
  for (std::size_t u = 0; u < stats.used.size(); ++u) {
    const auto& b = counts[stats.used[u]];
    j["bins"].push_back({{"col", b.col}, {"row", b.row}, {"coverage", b.coverage()},
                         {"fractions", {stats.fraction[0][u], stats.fraction[1][u]}}});
  }
  return j.dump(1) + "\n";
}

analysis::ColourProfile profile_for(const HeapPhotoSpec& s) {
  analysis::ColourProfile p;
  p.name = "synthetic";
  p.rejection_distance = 30;
  p.lightness_weight = 0.5;
  p.species = {{s.names[0], {s.colour_a}, s.particle_mm}, {s.names[1], {s.colour_b}, s.particle_mm}};
  p.background = {kBackdrop, kGap};
  return p;
}

}  // namespace synth
