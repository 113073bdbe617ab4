#include <gtest/gtest.h>

#include "analysis/lighting.hpp"

using namespace analysis;

namespace {
// a two-colour checker under a light that falls off left to right by `gradient`
cv::Mat3b lit_checker(double gradient, cv::Mat3b* flat = nullptr) {
  cv::Mat3b img(120, 160);
  if (flat) flat->create(120, 160);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double g = 1 - gradient * x / double(img.cols);
      const cv::Vec3b c = ((x / 8 + y / 8) % 2) ? cv::Vec3b(200, 100, 40) : cv::Vec3b(190, 220, 230);
      img(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(c[0] * g), cv::saturate_cast<uchar>(c[1] * g),
                            cv::saturate_cast<uchar>(c[2] * g));
      if (flat) (*flat)(y, x) = cv::Vec3b::all(cv::saturate_cast<uchar>(220 * g));
    }
  return img;
}
double left_right_ratio(const cv::Mat3b& img) {
  const double l = cv::mean(img(cv::Rect(0, 0, 32, img.rows)))[1];
  const double r = cv::mean(img(cv::Rect(img.cols - 32, 0, 32, img.rows)))[1];
  return r / l;
}
}  // namespace

TEST(Lighting, FlatFieldReferenceRemovesTheGradient) {
  cv::Mat3b flat;
  const cv::Mat3b img = lit_checker(0.4, &flat);
  EXPECT_LT(left_right_ratio(img), 0.75);
  EXPECT_NEAR(left_right_ratio(flat_field(img, flat)), 1.0, 0.03);
}

TEST(Lighting, AutoFlatFieldReducesTheGradient) {
  const cv::Mat3b img = lit_checker(0.4);
  const double before = left_right_ratio(img);
  const double after = left_right_ratio(flat_field_auto(img, cv::Mat1b(img.size(), 255)));
  EXPECT_GT(after, before + 0.5 * (1 - before));  // at least half the fall-off is gone
}

TEST(Lighting, GreyWorldEqualisesChannelMeans) {
  cv::Mat3b img(50, 50, cv::Vec3b(80, 120, 160));
  const cv::Scalar m = cv::mean(white_balance_grey_world(img, cv::Mat1b(img.size(), 255)));
  EXPECT_NEAR(m[0], m[1], 1.0);
  EXPECT_NEAR(m[1], m[2], 1.0);
}

// Particles (two colours) on a grid with dark gaps at the floor level 20, under a veil whose
// share rises smoothly from 0 at the left to 0.5 at the right: the veil is read from the gaps
// and taken off, so each colour comes back within a few levels where the veil is smooth over
// the window, and a veil-free image is left as it was.
TEST(Lighting, GlareVeilReadFromTheGapsIsTakenOff) {
  cv::Mat3b clean(120, 240), veiled(120, 240);
  for (int y = 0; y < clean.rows; ++y)
    for (int x = 0; x < clean.cols; ++x) {
      const bool gap = x % 10 == 0 || y % 10 == 0;
      const cv::Vec3b c = gap ? cv::Vec3b::all(20) : ((x / 10 + y / 10) % 2 ? cv::Vec3b(200, 100, 40) : cv::Vec3b(190, 220, 230));
      clean(y, x) = c;
      const double w = 0.5 * x / (clean.cols - 1.0);
      for (int k = 0; k < 3; ++k) veiled(y, x)[k] = cv::saturate_cast<uchar>((1 - w) * c[k] + w * 255);
    }
  const cv::Mat3b back = remove_veil(veiled, glare_veil(veiled, 20, 20));
  double worst = 0;
  for (int y = 20; y < 100; ++y)
    for (int x = 20; x < 220; ++x)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(double(back(y, x)[k]) - clean(y, x)[k]));
  EXPECT_LT(worst, 12) << "largest difference from the veil-free image";
  const double before = cv::norm(veiled(cv::Rect(200, 20, 20, 80)), clean(cv::Rect(200, 20, 20, 80)), cv::NORM_INF);
  EXPECT_GT(before, 100);
  EXPECT_EQ(cv::norm(remove_veil(clean, glare_veil(clean, 20, 20)), clean, cv::NORM_INF), 0);
}

// Two grey levels of particles (a grey camera: no dark channel to read a veil from) under a
// veil whose share rises from 0 at the left to 0.6 at the right, and the same veil over the
// empty backing (level 20, with sensor noise) as its reference: the share is read from the
// reference within 0.01 and taken off, so each level comes back within a few levels; a
// veil-free reference changes nothing.
TEST(Lighting, GlareVeilFromAReferencePhotoOfTheEmptyBox) {
  cv::Mat3b clean(120, 240), veiled(120, 240), empty(120, 240), dark_empty(120, 240);
  cv::RNG rng(3);
  for (int y = 0; y < clean.rows; ++y)
    for (int x = 0; x < clean.cols; ++x) {
      const cv::Vec3b c = cv::Vec3b::all((x / 10 + y / 10) % 2 ? 110 : 200);
      clean(y, x) = c;
      const double w = 0.6 * x / (clean.cols - 1.0);
      const double noise = rng.gaussian(4);
      for (int k = 0; k < 3; ++k) {
        veiled(y, x)[k] = cv::saturate_cast<uchar>((1 - w) * c[k] + w * 255);
        empty(y, x)[k] = cv::saturate_cast<uchar>((1 - w) * 20 + w * 255 + noise);
        dark_empty(y, x)[k] = cv::saturate_cast<uchar>(20 + std::abs(noise));
      }
    }
  const cv::Mat1f share = glare_veil_from_reference(empty, 5, 20);
  double worst_share = 0, worst = 0;
  for (int y = 10; y < 110; ++y)
    for (int x = 10; x < 230; ++x) worst_share = std::max(worst_share, std::abs(share(y, x) - 0.6 * x / 239.0));
  EXPECT_LT(worst_share, 0.01);
  const cv::Mat3b back = remove_veil(veiled, share);
  for (int y = 10; y < 110; ++y)
    for (int x = 10; x < 230; ++x) worst = std::max(worst, std::abs(double(back(y, x)[0]) - clean(y, x)[0]));
  EXPECT_LT(worst, 8) << "largest difference from the veil-free image";
  EXPECT_GT(cv::norm(veiled(cv::Rect(200, 20, 20, 80)), clean(cv::Rect(200, 20, 20, 80)), cv::NORM_INF), 60);
  // a reference with no veil: its share is its noise above the floor, a few levels at most
  EXPECT_LE(cv::norm(remove_veil(clean, glare_veil_from_reference(dark_empty, 5, 20)), clean, cv::NORM_INF), 4);
}
