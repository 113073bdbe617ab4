#include "analysis/colour_unmix.hpp"

#include "analysis/grey_levels.hpp"
#include "core/error.hpp"

namespace analysis {

namespace {

constexpr double kMinShare = 0.2;      // s1 + s2 below this: too dark to read
constexpr double kMaxOffPlane = 0.25;  // |v - s1 A - s2 B| / |v| above this: not a mix of the two

cv::Vec3d lit_bgr(const SpeciesColours& s) { return {double(s.colours[0][2]), double(s.colours[0][1]), double(s.colours[0][0])}; }

}  // namespace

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

UnmixStats unmix_two_species(const cv::Mat3b& image, cv::Mat1b& labels, const cv::Mat1b& heap, const ColourProfile& profile) {
  check_unmixable(profile);
  const cv::Vec3d a = lit_bgr(profile.species[0]), b = lit_bgr(profile.species[1]);
  const double aa = a.dot(a), bb = b.dot(b), ab = a.dot(b), det = aa * bb - ab * ab;
  UnmixStats stats;
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* px = image.ptr<cv::Vec3b>(y);
    const std::uint8_t* h = heap.ptr<std::uint8_t>(y);
    std::uint8_t* l = labels.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (!h[x]) continue;
      const cv::Vec3d v(px[x][0], px[x][1], px[x][2]);
      const double va = v.dot(a), vb = v.dot(b);
      const double s1 = (bb * va - ab * vb) / det, s2 = (aa * vb - ab * va) / det;
      if (s1 + s2 < kMinShare) continue;
      const cv::Vec3d off = v - s1 * a - s2 * b;
      if (off.dot(off) > kMaxOffPlane * kMaxOffPlane * v.dot(v)) continue;
      ++stats.unmixed_px;
      const std::uint8_t want = s1 > s2 ? 0 : 1;
      if (l[x] != want) l[x] = want, ++stats.relabelled_px;
    }
  }
  return stats;
}

}  // namespace analysis
