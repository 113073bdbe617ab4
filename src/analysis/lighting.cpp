#include "analysis/lighting.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace analysis {

cv::Mat3b white_balance_grey_world(const cv::Mat3b& bgr, const cv::Mat1b& roi) {
  const cv::Scalar m = cv::mean(bgr, roi);
  const double grey = (m[0] + m[1] + m[2]) / 3.0;
  cv::Mat3b out;
  cv::Mat3f f;
  bgr.convertTo(f, CV_32F);
  cv::multiply(f, cv::Scalar(grey / std::max(m[0], 1.0), grey / std::max(m[1], 1.0), grey / std::max(m[2], 1.0)), f);
  f.convertTo(out, CV_8U);
  return out;
}

cv::Mat3b flat_field(const cv::Mat3b& bgr, const cv::Mat3b& flat_in) {
  cv::Mat3b flat = flat_in;
  if (flat.size() != bgr.size()) cv::resize(flat_in, flat, bgr.size(), 0, 0, cv::INTER_AREA);
  cv::Mat3f f, ff;
  bgr.convertTo(f, CV_32F);
  flat.convertTo(ff, CV_32F);
  cv::GaussianBlur(ff, ff, cv::Size(), 3.0);
  const cv::Scalar m = cv::mean(ff);
  cv::max(ff, 1.0, ff);
  cv::divide(f, ff, f);
  cv::multiply(f, m, f);
  cv::Mat3b out;
  f.convertTo(out, CV_8U);
  return out;
}

cv::Mat3b flat_field_auto(const cv::Mat3b& bgr, const cv::Mat1b& roi) {
  // work on a small copy: the trend is smooth by construction
  const double scale = std::min(1.0, 512.0 / std::max(bgr.cols, bgr.rows));
  cv::Mat3b small;
  cv::Mat1b small_roi;
  cv::resize(bgr, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::resize(roi, small_roi, small.size(), 0, 0, cv::INTER_NEAREST);
  cv::Mat3f lab;
  small.convertTo(lab, CV_32F, 1.0 / 255.0);
  cv::cvtColor(lab, lab, cv::COLOR_BGR2Lab);
  std::vector<cv::Mat1f> ch;
  cv::split(lab, ch);
  // particle pixels: brighter than the ROI's dark background (Otsu on L inside the ROI)
  cv::Mat1b l8;
  ch[0].convertTo(l8, CV_8U, 2.55);
  cv::Mat1b fg;
  cv::threshold(l8, fg, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::bitwise_and(fg, small_roi, fg);
  cv::Mat1f w, lw;
  fg.convertTo(w, CV_32F, 1.0 / 255.0);
  cv::multiply(ch[0], w, lw);
  const double sigma = std::max(small.cols, small.rows) / 8.0;
  cv::GaussianBlur(lw, lw, cv::Size(), sigma);
  cv::GaussianBlur(w, w, cv::Size(), sigma);
  cv::Mat1f trend;
  cv::divide(lw, cv::max(w, 1e-3), trend);
  const double target = cv::mean(trend, fg)[0];
  cv::Mat1f gain;
  cv::divide(target, cv::max(trend, 1.0), gain);
  cv::min(gain, 3.0, gain);
  cv::resize(gain, gain, bgr.size(), 0, 0, cv::INTER_LINEAR);
  // apply the gain to lightness only, at full resolution
  cv::Mat3f full;
  bgr.convertTo(full, CV_32F, 1.0 / 255.0);
  cv::cvtColor(full, full, cv::COLOR_BGR2Lab);
  std::vector<cv::Mat1f> fch;
  cv::split(full, fch);
  cv::multiply(fch[0], gain, fch[0]);
  cv::min(fch[0], 100.0, fch[0]);
  cv::merge(fch, full);
  cv::cvtColor(full, full, cv::COLOR_Lab2BGR);
  cv::Mat3b out;
  full.convertTo(out, CV_8U, 255.0);
  return out;
}

namespace {

// w = (v - floor) / (255 - floor), clamped to [0, 0.9], per pixel of the veil's level v
cv::Mat1f veil_share(const cv::Mat1f& level, double floor) {
  cv::Mat1f share(level.size());
  const float f = static_cast<float>(floor);
  for (int y = 0; y < level.rows; ++y) {
    const float* v = level.ptr<float>(y);
    float* w = share.ptr<float>(y);
    // the veil lifts the floor f to f (1 - w) + 255 w
    for (int x = 0; x < level.cols; ++x) w[x] = std::clamp((v[x] - f) / (255.0f - f), 0.0f, 0.9f);
  }
  return share;
}

cv::Mat1b darkest_channel(const cv::Mat3b& bgr) {
  cv::Mat1b dark(bgr.size());
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    std::uint8_t* d = dark.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) d[x] = std::min({p[x][0], p[x][1], p[x][2]});
  }
  return dark;
}

}  // namespace

cv::Mat3b remove_veil(const cv::Mat3b& bgr, const cv::Mat1f& share) {
  cv::Mat3b out(bgr.size());
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const float* s = share.ptr<float>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const float w = s[x];
      for (int c = 0; c < 3; ++c) o[x][c] = cv::saturate_cast<std::uint8_t>((p[x][c] - 255.0f * w) / (1 - w));
    }
  }
  return out;
}

cv::Mat1f glare_veil(const cv::Mat3b& bgr, double window_px, double floor) {
  const int k = std::max(3, 2 * static_cast<int>(std::lround(window_px / 2)) + 1);
  cv::Mat1b lowest;
  cv::erode(darkest_channel(bgr), lowest, cv::getStructuringElement(cv::MORPH_RECT, {k, k}), {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::Mat1f veil;
  lowest.convertTo(veil, CV_32F);
  cv::GaussianBlur(veil, veil, cv::Size(), k / 2.0, 0, cv::BORDER_REPLICATE);
  return veil_share(veil, floor);
}

cv::Mat1f glare_veil_from_reference(const cv::Mat3b& empty, double smooth_px, double floor) {
  cv::Mat1f veil;
  darkest_channel(empty).convertTo(veil, CV_32F);
  if (smooth_px > 0) cv::GaussianBlur(veil, veil, cv::Size(), smooth_px, 0, cv::BORDER_REPLICATE);
  return veil_share(veil, floor);
}

}  // namespace analysis
