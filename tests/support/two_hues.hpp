// A profile of two species of two hues (A light beige, B blue, on a dark backing) and pixels
// mixed from their lit colours, for the tests of unmixing and of the see-through split.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace two_hues {

inline analysis::ColourProfile profile() {
  analysis::ColourProfile p;
  p.name = "test";
  p.species = {{"A", {{230, 220, 190}}, 1.0}, {"B", {{40, 90, 190}}, 1.0}};
  p.background = {{20, 20, 20}};
  return p;
}

// s1 A + s2 B as a BGR pixel
inline cv::Vec3b mix(double s1, double s2) {
  const double a[3] = {190, 220, 230}, b[3] = {190, 90, 40};
  cv::Vec3b v;
  for (int k = 0; k < 3; ++k) v[k] = cv::saturate_cast<std::uint8_t>(s1 * a[k] + s2 * b[k]);
  return v;
}

}  // namespace two_hues
