#include "report/concentration_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "analysis/labels.hpp"
#include "core/text.hpp"

namespace report {
namespace {

cv::Vec3b bgr(const analysis::Rgb& c) { return {c[2], c[1], c[0]}; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

cv::Mat3b classification_overlay(const analysis::AnalysisResult& r, int max_side) {
  const double scale = std::min(1.0, double(max_side) / std::max(r.labels.cols, r.labels.rows));
  const int w = scale < 1.0 ? std::max(1, int(std::lround(r.labels.cols * scale))) : r.labels.cols;
  const int h = scale < 1.0 ? std::max(1, int(std::lround(r.labels.rows * scale))) : r.labels.rows;
  // nearest-neighbour sampling of the labels, the heap mask and the photo in one pass (a
  // resize of each, the photo's by area, cost several times the painting itself)
  std::vector<int> sx(w);
  for (int x = 0; x < w; ++x) sx[x] = std::min(r.labels.cols - 1, int(std::floor(x * double(r.labels.cols) / w)));
  std::vector<cv::Vec3b> colour(r.profile.species.size());
  for (std::size_t i = 0; i < colour.size(); ++i) colour[i] = bgr(r.profile.species[i].colours.front());
  cv::Mat3b out(h, w);
  cv::Mat1b heap(h, w);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y) {
    const int src_y = std::min(r.labels.rows - 1, int(std::floor(y * double(r.labels.rows) / h)));
    const auto* labels = r.labels.ptr<std::uint8_t>(src_y);
    const auto* in_heap = r.heap.ptr<std::uint8_t>(src_y);
    const auto* img = r.image.ptr<cv::Vec3b>(src_y);
    auto* o = out.ptr<cv::Vec3b>(y);
    auto* hp = heap.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const std::uint8_t l = labels[sx[x]];
      hp[x] = in_heap[sx[x]];
      if (analysis::is_species(l)) o[x] = colour[l];
      else if (l == analysis::kUnclassified) o[x] = {255, 0, 255};
      else if (l == analysis::kBackground) o[x] = {30, 30, 30};
      else o[x] = img[sx[x]] * 0.35;  // outside the ROI: the photo, dimmed
    }
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(heap, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, cv::Scalar(0, 230, 255), std::max(1, out.cols / 600));
  for (std::size_t k : r.main.stats.used) {
    const auto& b = r.main.counts[k];
    const cv::Rect2d rc = r.main.grid.rect_px(b.col, b.row);
    cv::rectangle(out, cv::Point(int(rc.x * scale), int(rc.y * scale)),
                  cv::Point(int((rc.x + rc.width) * scale), int((rc.y + rc.height) * scale)), cv::Scalar(255, 255, 255), 1);
  }
  return out;
}

cv::Mat3b concentration_map(const analysis::AnalysisResult& r, std::size_t species) {
  const auto& m = r.main;
  int c0 = 1 << 30, c1 = -(1 << 30), r0 = 1 << 30, r1 = -(1 << 30);
  for (const auto& b : m.counts) c0 = std::min(c0, b.col), c1 = std::max(c1, b.col), r0 = std::min(r0, b.row), r1 = std::max(r1, b.row);
  const int ncols = c1 - c0 + 1, nrows = r1 - r0 + 1;
  const int cell = std::clamp(900 / std::max(ncols, nrows), 12, 60);
  const int left = 70, bottom = 50, top = 70, right = 130;
  cv::Mat3b out(top + nrows * cell + bottom, left + ncols * cell + right, cv::Vec3b(255, 255, 255));
  cv::Mat1b scale_in(1, 256);
  for (int i = 0; i < 256; ++i) scale_in(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat3b lut;
  cv::applyColorMap(scale_in, lut, cv::COLORMAP_VIRIDIS);
  auto colour_of = [&](double f) { return lut(0, std::clamp(int(std::lround(f * 255)), 0, 255)); };
  // used bins in colour, heap-touched but unused bins hatched grey
  std::vector<char> used(m.counts.size(), 0);
  for (std::size_t j = 0; j < m.stats.used.size(); ++j) used[m.stats.used[j]] = 1;
  std::size_t j = 0;
  for (std::size_t k = 0; k < m.counts.size(); ++k) {
    const auto& b = m.counts[k];
    const cv::Rect rc(left + (b.col - c0) * cell, top + (r1 - b.row) * cell, cell, cell);
    if (used[k]) {
      cv::rectangle(out, rc, cv::Scalar(colour_of(m.stats.fraction[species][j++])), cv::FILLED);
    } else {
      cv::rectangle(out, rc, cv::Scalar(225, 225, 225), cv::FILLED);
    }
    cv::rectangle(out, rc, cv::Scalar(120, 120, 120), 1);
  }
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const auto& s = m.stats.species[species];
  cv::putText(out, r.profile.species[species].name + " fraction per " + fmt("%g", m.bin_mm) + " mm bin   CoV " +
                       core::cov_text(s.cov) + "  (" + std::to_string(m.stats.used.size()) + " bins)",
              {10, 26}, font, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  // axes: bin edges in mm from the box's bottom-left corner
  const int tick_every = std::max(1, ncols / 8);
  for (int c = c0; c <= c1 + 1; c += tick_every)
    cv::putText(out, fmt("%g", c * m.bin_mm), {left + (c - c0) * cell - 8, top + nrows * cell + 18}, font, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (int rr = r0; rr <= r1 + 1; rr += std::max(1, nrows / 8))
    cv::putText(out, fmt("%g", rr * m.bin_mm), {left - 40, top + (r1 + 1 - rr) * cell + 4}, font, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(out, "x (mm)", {left + ncols * cell / 2 - 20, top + nrows * cell + 40}, font, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(out, "z (mm)", {5, top - 14}, font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  // colour bar
  const int bx = left + ncols * cell + 30, bh = nrows * cell;
  for (int y = 0; y < bh; ++y)
    cv::line(out, {bx, top + y}, {bx + 20, top + y}, cv::Scalar(colour_of(1.0 - double(y) / bh)), 1);
  cv::rectangle(out, cv::Rect(bx, top, 20, bh), cv::Scalar(0, 0, 0), 1);
  for (int t = 0; t <= 4; ++t)
    cv::putText(out, fmt("%.2f", t / 4.0), {bx + 26, top + bh - t * bh / 4 + 4}, font, 0.4, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  cv::putText(out, "C", {bx + 4, top - 8}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return out;
}

cv::Mat3b found_corners_picture(const analysis::AnalysisResult& r) {
  cv::Mat3b img = r.input_preview.clone();
  if (img.empty() || !r.found_box) return img;
  const double f = r.input_preview_scale;
  std::vector<cv::Point> quad;
  for (const auto& c : r.found_box->corners) quad.emplace_back(cvRound(c.x * f * 16), cvRound(c.y * f * 16));
  const int thick = std::max(2, img.cols / 400);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{quad}, true, cv::Scalar(0, 0, 255), thick, cv::LINE_AA, 4);
  for (std::size_t i = 0; i < quad.size(); ++i) {
    const cv::Point p(quad[i].x / 16, quad[i].y / 16);
    cv::circle(img, p, 3 * thick, cv::Scalar(0, 255, 255), thick, cv::LINE_AA);
    cv::putText(img, std::to_string(i + 1), p + cv::Point(4 * thick, -4 * thick), cv::FONT_HERSHEY_SIMPLEX, 0.4 * thick,
                cv::Scalar(0, 255, 255), thick, cv::LINE_AA);
  }
  return img;
}

}  // namespace report
