#include "analysis/heap_mask.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "analysis/labels.hpp"

namespace analysis {

namespace {

// The pixels of a source axis of n that output cell i of m covers, by area: source span
// [i s, (i + 1) s), cut at n (cv::resize's INTER_AREA, given a scale 1 / s).
struct AreaWeights {
  std::vector<int> first;  // (m + 1) offsets into index/weight
  std::vector<int> index;
  std::vector<float> weight;
  std::vector<double> width;  // (m) the cell's width inside the axis (the last may be cut)
  AreaWeights(int n, int m, double s) {
    first.push_back(0);
    for (int i = 0; i < m; ++i) {
      const double a = i * s, b = std::min<double>(n, (i + 1) * s);
      for (int p = static_cast<int>(std::floor(a)); p < std::min<int>(n, static_cast<int>(std::ceil(b))); ++p) {
        const double w = std::min<double>(b, p + 1) - std::max<double>(a, p);
        if (w > 1e-9) index.push_back(p), weight.push_back(static_cast<float>(w));
      }
      first.push_back(static_cast<int>(index.size()));
      width.push_back(std::max(b - a, 1e-9));
    }
  }
};

// The share of species pixels over each cell of side 1 / scale laid on the labels (size of
// them), as 0-255: what an area resize of the species mask gives, without the mask. Summed down the
// columns first (contiguous, vectorised): on a 24 MP photo the mask and its general-ratio
// area resize cost 15 ms, this ~2.
cv::Mat1b species_share(const cv::Mat1b& labels, cv::Size size, double scale) {
  const AreaWeights wx(labels.cols, size.width, 1 / scale), wy(labels.rows, size.height, 1 / scale);
  cv::Mat1b out(size);
#pragma omp parallel
  {
    std::vector<float> down(labels.cols);  // per pixel column, the cell row's weighted species pixels
#pragma omp for schedule(static)
    for (int j = 0; j < size.height; ++j) {
      std::fill(down.begin(), down.end(), 0.0f);
      for (int k = wy.first[j]; k < wy.first[j + 1]; ++k) {
        const std::uint8_t* l = labels.ptr<std::uint8_t>(wy.index[k]);
        const float w = wy.weight[k];
        for (int x = 0; x < labels.cols; ++x) down[x] += l[x] < kMaxSpecies ? w : 0.0f;
      }
      std::uint8_t* o = out.ptr<std::uint8_t>(j);
      for (int i = 0; i < size.width; ++i) {
        double n = 0;
        for (int k = wx.first[i]; k < wx.first[i + 1]; ++k) n += double(wx.weight[k]) * down[wx.index[k]];
        // of the cell's area inside the image, as INTER_AREA divides a cut cell
        o[i] = cv::saturate_cast<std::uint8_t>(255 * n / (wx.width[i] * wy.width[j]));
      }
    }
  }
  return out;
}

// The cell mask brought back to the labels' size by bilinear interpolation (half or more is
// inside; cv::resize's INTER_LINEAR geometry) and cut by the ROI, in one pass. Between two
// rows of cells the pixels fall into spans whose four surrounding cells are all inside or
// all outside, most of the image, and are filled as such; only the pixels between unequal
// cells are interpolated.
cv::Mat1b full_size(const cv::Mat1b& cells, cv::Size size, const cv::Mat1b& roi) {
  cv::Mat1b out(size);
  // pixel centre x lies at cell coordinate (x + 0.5) m / n - 0.5, clamped at the edges
  auto sample = [](int x, int n, int m, int& i0, int& i1, float& a) {
    const float u = float((x + 0.5) * m / n - 0.5);
    i0 = static_cast<int>(std::floor(u));
    a = u - float(i0);
    if (i0 < 0) i0 = 0, a = 0;
    if (i0 >= m - 1) i0 = m - 1, a = 0;
    i1 = std::min(i0 + 1, m - 1);
  };
  std::vector<int> x0(size.width), x1(size.width);
  std::vector<float> ax(size.width);
  for (int x = 0; x < size.width; ++x) sample(x, size.width, cells.cols, x0[x], x1[x], ax[x]);
  // first pixel of each cell column's run (the pixels whose left cell is that column)
  std::vector<int> run_start(cells.cols + 1, size.width);
  for (int x = size.width - 1; x >= 0; --x) run_start[x0[x]] = x;
  for (int j = cells.cols - 1; j >= 0; --j) run_start[j] = std::min(run_start[j], run_start[j + 1]);
  struct Span {
    int begin, end;
    int value;  // 0 or 255, or -1: interpolate
  };
#pragma omp parallel
  {
    std::vector<Span> spans;
    int spans_of = -1;  // the cell row the spans were made for
#pragma omp for schedule(static)
    for (int y = 0; y < size.height; ++y) {
      int y0, y1;
      float ay;
      sample(y, size.height, cells.rows, y0, y1, ay);
      const std::uint8_t *k0 = cells.ptr<std::uint8_t>(y0), *k1 = cells.ptr<std::uint8_t>(y1);
      const int key = ay == 0 ? -2 - y0 : y0;  // a row on its cells' centre line reads only k0
      if (spans_of != key) {
        spans.clear();
        for (int j = 0; j < cells.cols; ++j) {
          if (run_start[j] == run_start[j + 1]) continue;  // no pixel has this left cell
          const int jn = std::min(j + 1, cells.cols - 1);
          const int c = k0[j];
          const bool equal = k0[jn] == c && (ay == 0 || (k1[j] == c && k1[jn] == c));
          const int v = equal ? c : -1;
          if (!spans.empty() && v >= 0 && spans.back().value == v) spans.back().end = run_start[j + 1];
          else spans.push_back({run_start[j], run_start[j + 1], v});
        }
        spans_of = key;
      }
      const std::uint8_t* r = roi.empty() ? nullptr : roi.ptr<std::uint8_t>(y);
      std::uint8_t* o = out.ptr<std::uint8_t>(y);
      for (const Span& sp : spans) {
        if (sp.value >= 0) {
          const auto c = static_cast<std::uint8_t>(sp.value);
          if (r)
            for (int i = sp.begin; i < sp.end; ++i) o[i] = c & r[i];
          else
            std::fill(o + sp.begin, o + sp.end, c);
          continue;
        }
        for (int i = sp.begin; i < sp.end; ++i) {
          const int i0 = x0[i], i1 = x1[i];
          const float top = k0[i0] + ax[i] * (k0[i1] - k0[i0]), bottom = k1[i0] + ax[i] * (k1[i1] - k1[i0]);
          const std::uint8_t v = top + ay * (bottom - top) >= 127.5f ? 255 : 0;
          o[i] = r ? v & r[i] : v;
        }
      }
    }
  }
  return out;
}

}  // namespace

cv::Mat1b heap_mask(const cv::Mat1b& labels, const cv::Mat1b& roi, double particle_px) {
  const double scale = std::min(1.0, 4.0 / std::max(particle_px, 1.0));
  const cv::Size small(std::max(1, static_cast<int>(std::lround(labels.cols * scale))),
                       std::max(1, static_cast<int>(std::lround(labels.rows * scale))));
  cv::Mat1b work;
  if (scale < 1.0) work = species_share(labels, small, scale);
  else cv::compare(labels, cv::Scalar(kMaxSpecies), work, cv::CMP_LT);  // 255 where is_species
  cv::threshold(work, work, 40, 255, cv::THRESH_BINARY);
  const int k = std::max(3, 2 * static_cast<int>(std::ceil(particle_px * scale)) + 1);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k});
  // pad so the closing does not eat into the region at the image edges
  cv::Mat1b padded;
  cv::copyMakeBorder(work, padded, k, k, k, k, cv::BORDER_REPLICATE);
  cv::morphologyEx(padded, padded, cv::MORPH_CLOSE, kernel);
  work = padded(cv::Rect(k, k, work.cols, work.rows)).clone();

  // fill holes: whatever the outside cannot reach is inside
  cv::Mat1b outside;
  cv::copyMakeBorder(work, outside, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::floodFill(outside, cv::Point(0, 0), 128);
  cv::Mat1b filled = (outside(cv::Rect(1, 1, work.cols, work.rows)) != 128);

  // drop specks: stray particles or colour noise outside the heap
  cv::Mat labels_cc, stats, centroids;
  const int n = cv::connectedComponentsWithStats(filled, labels_cc, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int i = 1; i < n; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  cv::Mat1b kept(filled.size(), 0);
  for (int y = 0; y < filled.rows; ++y) {
    const int* cc = labels_cc.ptr<int>(y);
    auto* o = kept.ptr<std::uint8_t>(y);
    for (int x = 0; x < filled.cols; ++x)
      if (cc[x] > 0 && stats.at<int>(cc[x], cv::CC_STAT_AREA) * 50 >= largest) o[x] = 255;
  }
  if (scale < 1.0) return full_size(kept, labels.size(), roi);
  if (!roi.empty()) cv::bitwise_and(kept, roi, kept);
  return kept;
}

}  // namespace analysis
