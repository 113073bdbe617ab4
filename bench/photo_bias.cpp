// Where the photo path's pixel classification goes wrong, pixel by pixel: an analysis-style
// render (exact species colours) against `segheap analyse`'s overlay.png of a photo-style
// render of the same frame (no perspective, so the analysed image is the render's own grid).
//   bench/photo_bias.sh runs it end to end; by hand:
//   build/bench/photo_bias TRUTH.png OVERLAY.png "R,G,B" "R,G,B" [BIN_PX=100]
// (the two species' colours in the render; the overlay paints them in the profile's first
// colours, read here from the overlay itself). Prints the confusion of the two, the per-bin
// fraction measured against the true one (slope 1 = unbiased), the gap runs between
// particles by the species on either side, and how far the measured boundary sits from the
// true one where the two species meet along a row.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace {

cv::Vec3b bgr(const char* text) {
  int r = 0, g = 0, b = 0;
  if (std::sscanf(text, "%d,%d,%d", &r, &g, &b) != 3) {
    std::fprintf(stderr, "photo_bias: a colour is R,G,B, got '%s'\n", text);
    std::exit(2);
  }
  return cv::Vec3b(b, g, r);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: photo_bias TRUTH.png OVERLAY.png \"R,G,B\" \"R,G,B\" [BIN_PX]\n");
    return 2;
  }
  const cv::Mat3b truth = cv::imread(argv[1]), overlay = cv::imread(argv[2]);
  if (truth.empty() || overlay.empty() || truth.size() != overlay.size()) {
    std::fprintf(stderr, "photo_bias: need two readable images of one size\n");
    return 2;
  }
  const cv::Vec3b a = bgr(argv[3]), b = bgr(argv[4]);
  const int bin = argc > 5 ? std::atoi(argv[5]) : 100;
  // the overlay's species colours: those under the two species' truth pixels most often
  auto truth_class = [&](const cv::Vec3b& c) { return c == a ? 0 : c == b ? 1 : 2; };
  std::vector<std::pair<cv::Vec3b, long>> seen[2];
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const int t = truth_class(truth(y, x));
      if (t > 1) continue;
      auto& v = seen[t];
      bool found = false;
      for (auto& [c, n] : v)
        if (c == overlay(y, x)) ++n, found = true;
      if (!found && v.size() < 64) v.push_back({overlay(y, x), 1});
    }
  cv::Vec3b oa, ob;
  for (int s = 0; s < 2; ++s) {
    long best = -1;
    for (auto& [c, n] : seen[s])
      if (n > best) best = n, (s == 0 ? oa : ob) = c;
  }
  // measured class: 0, 1, or 2 = anything else (gap, unclassified, outlines)
  auto measured = [&](int y, int x) { return overlay(y, x) == oa ? 0 : overlay(y, x) == ob ? 1 : 2; };

  long confusion[3][3] = {};
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) ++confusion[truth_class(truth(y, x))][measured(y, x)];
  std::printf("truth \\ measured     species 1     species 2     other\n");
  for (int t = 0; t < 2; ++t)
    std::printf("species %d        %12ld  %12ld  %12ld\n", t + 1, confusion[t][0], confusion[t][1], confusion[t][2]);
  // the same after the whole-pixel shift of the overlay that matches the truth best (the
  // corners' pixel convention can move the analysed grid by a pixel, which swaps a strip
  // along every boundary without changing any bin's fraction)
  int best_dx = 0, best_dy = 0;
  long best_swapped = -1, shifted[3][3] = {};
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      long c[3][3] = {};
      for (int y = 2; y < truth.rows - 2; ++y)
        for (int x = 2; x < truth.cols - 2; ++x) ++c[truth_class(truth(y, x))][measured(y + dy, x + dx)];
      const long swapped = c[0][1] + c[1][0];
      if (best_swapped < 0 || swapped < best_swapped) {
        best_swapped = swapped, best_dx = dx, best_dy = dy;
        for (int i = 0; i < 9; ++i) shifted[i / 3][i % 3] = c[i / 3][i % 3];
      }
    }
  std::printf("the same with the overlay shifted by (%d, %d) px, where the fewest pixels swap species:\n", best_dx, best_dy);
  for (int t = 0; t < 2; ++t)
    std::printf("species %d        %12ld  %12ld  %12ld\n", t + 1, shifted[t][0], shifted[t][1], shifted[t][2]);

  // bins from the bottom-left corner, at least half covered by particles in the truth
  std::vector<double> tf, mf;
  for (int by = 0; (by + 1) * bin <= truth.rows; ++by)
    for (int bx = 0; (bx + 1) * bin <= truth.cols; ++bx) {
      long tc[3] = {}, mc[3] = {};
      for (int y = truth.rows - (by + 1) * bin; y < truth.rows - by * bin; ++y)
        for (int x = bx * bin; x < (bx + 1) * bin; ++x) ++tc[truth_class(truth(y, x))], ++mc[measured(y, x)];
      if (tc[0] + tc[1] < bin * bin / 2 || mc[0] + mc[1] == 0) continue;
      tf.push_back(double(tc[0]) / double(tc[0] + tc[1]));
      mf.push_back(double(mc[0]) / double(mc[0] + mc[1]));
    }
  const double n = double(tf.size());
  double mt = 0, mm = 0, sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < tf.size(); ++i) mt += tf[i] / n, mm += mf[i] / n;
  for (std::size_t i = 0; i < tf.size(); ++i)
    sxy += (tf[i] - mt) * (mf[i] - mm), sxx += (tf[i] - mt) * (tf[i] - mt), syy += (mf[i] - mm) * (mf[i] - mm);
  std::printf("bins %zu: species 1 fraction true %.4f (CoV %.4f), measured %.4f (CoV %.4f); measured = %.3f + %.3f x true, r %.3f\n",
              tf.size(), mt, std::sqrt(sxx / n) / mt, mm, std::sqrt(syy / n) / mm, mm - sxy / sxx * mt, sxy / sxx,
              sxy / std::sqrt(sxx * syy));

  // along rows: direct contacts and gap runs of 1-6 px between species pixels, by pair
  long direct[3] = {}, gaps[3][7] = {};
  const char* pair[3] = {"1|1", "2|2", "1|2"};
  for (const bool in_truth : {true, false}) {
    for (auto& d : direct) d = 0;
    for (auto& g : gaps)
      for (auto& v : g) v = 0;
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 0; x + 1 < truth.cols;) {
        auto cls = [&](int xx) { return in_truth ? truth_class(truth(y, xx)) : measured(y, xx); };
        const int l = cls(x);
        if (l > 1) {
          ++x;
          continue;
        }
        int e = x + 1;
        while (e < truth.cols && cls(e) == 2) ++e;
        if (e < truth.cols) {
          const int r = cls(e), len = e - x - 1, k = l == r ? l : 2;
          if (len == 0) ++direct[k];
          else if (len <= 6) ++gaps[k][len];
        }
        x = e;
      }
    std::printf("%s, along rows: pair, direct contacts, gap runs of 1..6 px\n", in_truth ? "truth" : "measured");
    for (int k = 0; k < 3; ++k) {
      std::printf("  %s %8ld  ", pair[k], direct[k]);
      for (int len = 1; len <= 6; ++len) std::printf(" %6ld", gaps[k][len]);
      std::printf("\n");
    }
  }

  // where the species meet along a row (4 px of each on either side in the truth): how many
  // of the 8 pixels the measurement gives the left species, minus the true 4
  for (int left = 0; left < 2; ++left) {
    long sum = 0, count = 0;
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 4; x + 5 < truth.cols; ++x) {
        if (truth_class(truth(y, x)) != left || truth_class(truth(y, x + 1)) != 1 - left) continue;
        bool clean = true;
        for (int k = 0; k < 4; ++k)
          clean = clean && truth_class(truth(y, x - k)) == left && truth_class(truth(y, x + 1 + k)) == 1 - left;
        if (!clean) continue;
        int own = 0, other = 0;
        for (int k = -3; k <= 4; ++k) own += measured(y, x + k) == left, other += measured(y, x + k) == 1 - left;
        sum += own - 4, ++count;
      }
    std::printf("species %d left of species %d: the measured boundary is %+.3f px from the true one (%ld crossings)\n",
                left + 1, 2 - left, double(sum) / double(std::max(count, 1L)), count);
  }
  return 0;
}
