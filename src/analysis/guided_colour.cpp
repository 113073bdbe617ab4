#include "analysis/guided_colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace analysis {
namespace {

// The weight of a brightness gap, indexed by the gap in quarter levels (a sample's mean is
// taken over up to 4 pixels): exp(-gap^2 / (2 sigma^2)), with a floor so that a pixel unlike
// every sample near it (a highlight) keeps the triangle weights rather than none.
const std::array<float, 1021>& range_weights() {
  static const std::array<float, 1021> table = [] {
    std::array<float, 1021> t{};
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double gap = double(k) / 4;
      t[k] = float(std::exp(-gap * gap / (2 * kGuidedColourSigma * kGuidedColourSigma)) + 1e-4);
    }
    return t;
  }();
  return table;
}

// The two colour samples a pixel's coordinate falls between, and the second one's triangle
// weight (libjpeg's 3/4 and 1/4 for a factor of 2; the one sample, weight 0, for 1)
struct Taps {
  int first, second;
  float weight_second;
};
Taps taps(int pixel, int per_sample, int samples) {
  if (per_sample == 1) return {pixel, pixel, 0.0f};
  const double at = (pixel + 0.5) / per_sample - 0.5;  // in samples, centres at integers
  const int first = int(std::floor(at));
  const float w = float(at - first);
  return {std::clamp(first, 0, samples - 1), std::clamp(first + 1, 0, samples - 1), w};
}

}  // namespace

int colour_rows_needed(const JpegPlanes& p, int y1) {
  const int samples_down = (p.height + p.down - 1) / p.down;
  if (y1 <= 0) return 0;
  return taps(y1 - 1, p.down, samples_down).second + 1;
}

void guided_colour_rows(const JpegPlanes& p, int y0, int y1, cv::Mat3b& out) {
  const int cw = (p.width + p.across - 1) / p.across, ch = (p.height + p.down - 1) / p.down;
  if (y1 <= y0) return;
  const int v_lo = taps(y0, p.down, ch).first, v_hi = colour_rows_needed(p, y1);
  // each sample's mean brightness over the pixels it covers, in quarter levels (rounded)
  std::vector<int> mean(std::size_t(v_hi - v_lo) * std::size_t(cw));
  for (int v = v_lo; v < v_hi; ++v) {
    int* m = &mean[std::size_t(v - v_lo) * std::size_t(cw)];
    const int r0 = v * p.down, r1 = std::min(p.height, r0 + p.down);
    for (int u = 0; u < cw; ++u) {
      const int c0 = u * p.across, c1 = std::min(p.width, c0 + p.across);
      int sum = 0;
      for (int r = r0; r < r1; ++r)
        for (int c = c0; c < c1; ++c) sum += p.y(r, c);
      const int n = (r1 - r0) * (c1 - c0);
      m[u] = (4 * sum + n / 2) / n;
    }
  }
  // the horizontal taps repeat with the pixel's column: once per call
  std::vector<Taps> across(std::size_t(p.width));
  for (int x = 0; x < p.width; ++x) across[std::size_t(x)] = taps(x, p.across, cw);
  const float* const lut = range_weights().data();
  const auto to_byte = [](float v) { return static_cast<unsigned char>(std::clamp(v, 0.0f, 255.0f) + 0.5f); };
  for (int y = y0; y < y1; ++y) {
    const Taps down = taps(y, p.down, ch);
    const unsigned char* luma = p.y.ptr<unsigned char>(y);
    const unsigned char *cb0 = p.cb.ptr<unsigned char>(down.first), *cb1 = p.cb.ptr<unsigned char>(down.second);
    const unsigned char *cr0 = p.cr.ptr<unsigned char>(down.first), *cr1 = p.cr.ptr<unsigned char>(down.second);
    const int* m0 = &mean[std::size_t(down.first - v_lo) * std::size_t(cw)];
    const int* m1 = &mean[std::size_t(down.second - v_lo) * std::size_t(cw)];
    const float wy1 = down.weight_second, wy0 = 1.0f - wy1;
    cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < p.width; ++x) {
      const Taps& t = across[std::size_t(x)];
      const int a = t.first, b = t.second;
      const float wx1 = t.weight_second, wx0 = 1.0f - wx1;
      const int y4 = 4 * int(luma[x]);  // (a gap is at most 4 x 255 = 1020 quarter levels)
      const float w00 = wx0 * wy0 * lut[std::abs(y4 - m0[a])], w10 = wx1 * wy0 * lut[std::abs(y4 - m0[b])];
      const float w01 = wx0 * wy1 * lut[std::abs(y4 - m1[a])], w11 = wx1 * wy1 * lut[std::abs(y4 - m1[b])];
      const float inv = 1.0f / (w00 + w10 + w01 + w11);
      const float cb = (w00 * float(cb0[a]) + w10 * float(cb0[b]) + w01 * float(cb1[a]) + w11 * float(cb1[b])) * inv - 128.0f;
      const float cr = (w00 * float(cr0[a]) + w10 * float(cr0[b]) + w01 * float(cr1[a]) + w11 * float(cr1[b])) * inv - 128.0f;
      const float l = float(luma[x]);
      row[x] = cv::Vec3b(to_byte(l + 1.772f * cb), to_byte(l - 0.344136f * cb - 0.714136f * cr), to_byte(l + 1.402f * cr));
    }
  }
}

}  // namespace analysis
