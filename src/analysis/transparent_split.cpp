#include "analysis/transparent_split.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "analysis/colour_unmix.hpp"
#include "analysis/labels.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace analysis {

namespace {

constexpr int kMaxSmoothings = 10000;
constexpr double kValleyDepth = 0.5;  // a valley at most this share of the lower maximum beside it

// From the first maximum of h (its ends padded with zeros, so that a pile-up in the first bin
// is one): the lowest point before h rises again, and the next maximum after it; false if h
// does not rise again.
bool first_valley_of(const std::array<double, 256>& h, int& first, int& valley, int& next) {
  int i = 0;
  while (i < 255 && !(h[i] > (i ? h[i - 1] : 0) && h[i] >= h[i + 1])) ++i;
  first = i;
  while (i < 255 && h[i + 1] <= h[i]) ++i;
  valley = i;
  while (i < 255 && h[i + 1] >= h[i]) ++i;
  next = i;
  return h[next] > h[valley];
}

}  // namespace

TransparentOption TransparentOption::parse(const std::string& text) {
  TransparentOption o;
  const auto eq = text.find('=');
  o.species = text.substr(0, eq);
  if (o.species.empty()) throw core::InputError("--transparent", "expected NAME or NAME=SHARE, got '" + text + "'");
  if (eq != std::string::npos) {
    const double s = core::parse_double(text.substr(eq + 1), "--transparent");
    if (!(s > 0 && s < 1))
      throw core::InputError("--transparent", "the share in NAME=SHARE must lie between 0 and 1, got '" + text + "'");
    o.share = s;
  }
  return o;
}

std::optional<int> histogram_valley(const double (&histogram)[256], int* smoothings) {
  std::array<double, 256> h, next;
  std::copy(std::begin(histogram), std::end(histogram), h.begin());
  for (int taken = 0;; ++taken) {
    if (smoothings) *smoothings = taken;
    int first, valley, then;
    if (!first_valley_of(h, first, valley, then)) return std::nullopt;  // one group: smoothing makes no second
    if (h[valley] <= kValleyDepth * std::min(h[first], h[then])) return valley;
    if (taken == kMaxSmoothings) return std::nullopt;
    for (int i = 0; i < 256; ++i) next[i] = ((i ? h[i - 1] : 0) + h[i] + (i < 255 ? h[i + 1] : 0)) / 3;
    h = next;
  }
}

void check_transparent(const ColourProfile& profile, const TransparentOption& option) {
  try {
    check_unmixable(profile);
  } catch (const core::InputError& e) {
    throw core::InputError("--transparent", e.message());
  }
  if (std::none_of(profile.species.begin(), profile.species.end(), [&](const SpeciesColours& s) { return s.name == option.species; }))
    throw core::InputError("--transparent", "no species '" + option.species + "' in the profile (" + profile.name + ": " +
                                                profile.species[0].name + ", " + profile.species[1].name + ")");
}

TransparentSplit split_transparent(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap,
                                   const ColourProfile& profile, const TransparentOption& option, cv::Mat1w* shares) {
  check_transparent(profile, option);
  TransparentSplit out;
  out.species = option.species;
  out.index = profile.species[0].name == option.species ? 0 : 1;
  const std::uint8_t mine = static_cast<std::uint8_t>(out.index), other = static_cast<std::uint8_t>(1 - out.index);
  const TwoColours plain = TwoColours::lit(profile);
  // each unmixed heap pixel's share of the species' colour, in 1/256ths (-1: not unmixed)
  cv::Mat1s bin(image.size(), std::int16_t(-1));
  double histogram[256] = {};
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* px = image.ptr<cv::Vec3b>(y);
    const std::uint8_t* h = heap.ptr<std::uint8_t>(y);
    std::int16_t* b = bin.ptr<std::int16_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      double s1, s2;
      if (!h[x] || !plain.solve(cv::Vec3d(px[x][0], px[x][1], px[x][2]), s1, s2)) continue;
      const double f = std::clamp((out.index == 0 ? s1 : s2) / (s1 + s2), 0.0, 1.0);
      b[x] = static_cast<std::int16_t>(std::min(255, static_cast<int>(f * 256)));
      histogram[b[x]] += 1;
      ++out.split_px;
    }
  }
  int from_bin = 0;
  if (option.share) {
    out.threshold = *option.share;
    out.given = true;
    out.method = "given (--transparent " + option.species + "=" + core::number_text(*option.share) + ")";
    from_bin = static_cast<int>(std::ceil(*option.share * 256));
  } else {
    const auto valley = histogram_valley(histogram, &out.smoothings);
    if (!valley)
      throw core::InputError("--transparent", "the heap's pixels show one group of shares of " + option.species +
                                                  "'s colour, no valley to split them at (is " + option.species +
                                                  " in the photo, and see-through?); give the split by hand: --transparent " +
                                                  option.species + "=SHARE");
    from_bin = *valley + 1;
    out.threshold = from_bin / 256.0;
    out.method = "first clear valley of the heap's shares above the other species' pile";
  }
  for (int y = 0; y < image.rows; ++y) {
    const std::int16_t* b = bin.ptr<std::int16_t>(y);
    std::uint8_t* l = labels.ptr<std::uint8_t>(y);
    std::uint16_t* sh = shares ? shares->ptr<std::uint16_t>(y) : nullptr;
    for (int x = 0; x < image.cols; ++x) {
      if (b[x] < 0) continue;
      const bool is_mine = b[x] >= from_bin;
      const std::uint8_t want = is_mine ? mine : other;
      if (l[x] != want) l[x] = want, ++out.relabelled_px;
      if (sh && is_mine) sh[x] = out.index == 0 ? kShareOne : 0;
    }
  }
  return out;
}

}  // namespace analysis
