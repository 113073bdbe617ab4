#include "analysis/colour_unmix.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/grey_levels.hpp"
#include "analysis/labels.hpp"
#include "core/error.hpp"

namespace analysis {

namespace {

cv::Vec3d bgr(const Rgb& c) { return {double(c[2]), double(c[1]), double(c[0])}; }

}  // namespace

TwoColours::TwoColours(const cv::Vec3d& a, const cv::Vec3d& b)
    : a_(a), b_(b), aa_(a.dot(a)), bb_(b.dot(b)), ab_(a.dot(b)), det_(aa_ * bb_ - ab_ * ab_) {}

bool TwoColours::solve(const cv::Vec3d& v, double& s1, double& s2) const {
  const double va = v.dot(a_), vb = v.dot(b_);
  s1 = (bb_ * va - ab_ * vb) / det_, s2 = (aa_ * vb - ab_ * va) / det_;
  if (s1 + s2 < kMinShare) return false;
  const cv::Vec3d off = v - s1 * a_ - s2 * b_;
  return off.dot(off) <= kMaxOffPlane * kMaxOffPlane * v.dot(v);
}

TwoColours TwoColours::lit(const ColourProfile& profile) {
  return TwoColours(bgr(profile.species[0].colours[0]), bgr(profile.species[1].colours[0]));
}

UnmixMode unmix_mode_from(const std::string& text, const std::string& where) {
  if (text == "labels") return UnmixMode::Labels;
  if (text == "shares") return UnmixMode::Shares;
  throw core::InputError(where, "expected labels or shares, got '" + text + "'");
}

const char* to_string(UnmixMode mode) {
  switch (mode) {
    case UnmixMode::Off: return "off";
    case UnmixMode::Labels: return "labels";
    case UnmixMode::Shares: return "shares";
  }
  return "?";
}

void check_unmixable(const ColourProfile& profile) {
  if (profile.species.size() != 2)
    throw core::InputError("--unmix", "splits pixels between two species; the profile (" + profile.name + ") has " +
                                          std::to_string(profile.species.size()));
  if (differ_in_brightness_only(profile))
    throw core::InputError("--unmix", "the two species' first colours (" + profile.species[0].name + ", " +
                                          profile.species[1].name +
                                          ") differ in brightness only: a pixel cannot be unmixed between grey levels "
                                          "(they are split at the photo's own grey level: --grey-threshold)");
}

UnmixStats unmix_two_species(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap, const ColourProfile& profile,
                             cv::Mat1w* shares) {
  check_unmixable(profile);
  const cv::Vec3d a = bgr(profile.species[0].colours[0]), b = bgr(profile.species[1].colours[0]);
  const cv::Vec3d k = profile.background.empty() ? cv::Vec3d() : bgr(profile.background[0]);
  const TwoColours plain = TwoColours::lit(profile), on_backing(a - k, b - k);
  UnmixStats stats;
  stats.mode = shares ? UnmixMode::Shares : UnmixMode::Labels;
  if (shares) shares->create(image.size()), shares->setTo(kNoShare);
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* px = image.ptr<cv::Vec3b>(y);
    const std::uint8_t* h = heap.ptr<std::uint8_t>(y);
    std::uint8_t* l = labels.ptr<std::uint8_t>(y);
    std::uint16_t* sh = shares ? shares->ptr<std::uint16_t>(y) : nullptr;
    for (int x = 0; x < image.cols; ++x) {
      if (!h[x]) continue;
      const cv::Vec3d v(px[x][0], px[x][1], px[x][2]);
      double s1, s2;
      // the classification says what is particle and what backing (at the half-way colour);
      // the shares only split the particle pixels between the species
      if (sh && l[x] != kBackground && on_backing.solve(v - k, s1, s2)) {
        const double f = std::clamp(s1 / (s1 + s2), 0.0, 1.0);
        sh[x] = static_cast<std::uint16_t>(std::lround(f * kShareOne));
        ++stats.shared_px;
      }
      if (!plain.solve(v, s1, s2)) continue;
      ++stats.unmixed_px;
      const std::uint8_t want = s1 > s2 ? 0 : 1;
      if (l[x] != want) l[x] = want, ++stats.relabelled_px;
    }
  }
  return stats;
}

}  // namespace analysis
