#include "render/photo_style.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace render {

std::vector<cv::Point2d> box_corners(const cv::Rect2d& b) {
  return {{b.x, b.y + b.height}, {b.x + b.width, b.y + b.height}, {b.x + b.width, b.y}, {b.x, b.y}};
}

namespace {

// The transparent species' pixels let (1 - opacity) of the bed behind them through: the bed's
// colour around them (a Gaussian of two diameters over the particles, background excluded)
// at half its brightness.
cv::Mat3b see_through(const cv::Mat3b& shaded, const cv::Mat1b& mask, const std::array<std::uint8_t, 3>& background,
                      double opacity, double particle_px) {
  const cv::Vec3b bg(background[2], background[1], background[0]);
  cv::Mat1b on_bed;  // 255 on the particles, 0 on the background
  cv::inRange(shaded, bg, bg, on_bed);
  on_bed = ~on_bed;
  cv::Mat3f colour, masked(shaded.size(), cv::Vec3f::all(0));
  shaded.convertTo(colour, CV_32FC3);
  colour.copyTo(masked, on_bed);
  cv::Mat1f bed;
  on_bed.convertTo(bed, CV_32F, 1.0 / 255);
  const double sigma = 2 * particle_px;
  cv::GaussianBlur(masked, masked, cv::Size(), sigma);
  cv::GaussianBlur(bed, bed, cv::Size(), sigma);
  cv::Mat3b out = shaded.clone();
  const float a = static_cast<float>(opacity);
  for (int y = 0; y < shaded.rows; ++y)
    for (int x = 0; x < shaded.cols; ++x) {
      if (!mask(y, x)) continue;
      const cv::Vec3f behind = bed(y, x) > 1e-3f ? masked(y, x) * (0.5f / bed(y, x)) : cv::Vec3f(bg[0], bg[1], bg[2]);
      const cv::Vec3f mixed = colour(y, x) * a + behind * (1 - a);
      out(y, x) = cv::Vec3b(cv::saturate_cast<std::uint8_t>(mixed[0]), cv::saturate_cast<std::uint8_t>(mixed[1]),
                            cv::saturate_cast<std::uint8_t>(mixed[2]));
    }
  return out;
}

}  // namespace

Photo make_photo(const cv::Mat3b& shaded_in, const cv::Rect2d& box_px, const std::array<std::uint8_t, 3>& background,
                 const PhotoOptions& o, const cv::Mat1b& see_through_mask, double particle_px) {
  Photo p;
  const cv::Mat3b shaded = see_through_mask.empty() || o.transparent.empty()
                               ? shaded_in
                               : see_through(shaded_in, see_through_mask, background, o.opacity, particle_px);
  // the walls and floor seen edge-on as a frame, the room beyond: the image grows by both
  const int side = std::max(shaded.cols, shaded.rows);
  const int fw = static_cast<int>(std::lround(o.frame * side)), mw = static_cast<int>(std::lround(o.margin * side));
  cv::Mat3b framed = shaded;
  cv::Rect2d box = box_px;
  if (fw + mw > 0) {
    auto bgr = [](const std::array<std::uint8_t, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); };
    cv::Mat3b walls;
    cv::copyMakeBorder(shaded, walls, fw, fw, fw, fw, cv::BORDER_CONSTANT, bgr(o.frame_rgb));
    cv::copyMakeBorder(walls, framed, mw, mw, mw, mw, cv::BORDER_CONSTANT, bgr(o.room_rgb));
    box.x += fw + mw, box.y += fw + mw;
  }
  cv::Mat3f img;
  framed.convertTo(img, CV_32FC3);
  // light falling off from left to right
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<cv::Vec3f>(y);
    for (int x = 0; x < img.cols; ++x) row[x] *= static_cast<float>(1.0 - o.light_gradient * x / std::max(1, img.cols - 1));
  }
  if (o.bloom > 0) {
    cv::Mat3f bright, glow;
    cv::subtract(img, cv::Scalar::all(180), bright);
    bright = cv::max(bright, 0.0f);
    cv::GaussianBlur(bright, glow, cv::Size(), o.bloom_px);
    img += glow * o.bloom;
  }
  if (o.glare > 0) {
    // the band's middle runs at 30 degrees to the horizontal through the middle of the
    // interior's width, a fifth of its height above the floor (across a heap)
    const cv::Point2d c(box.x + box.width / 2, box.y + 0.8 * box.height);
    const double nx = std::sin(CV_PI / 6), ny = std::cos(CV_PI / 6), half = 0.06 * std::max(img.cols, img.rows);
    for (int y = 0; y < img.rows; ++y) {
      auto* row = img.ptr<cv::Vec3f>(y);
      for (int x = 0; x < img.cols; ++x) {
        const double d = ((x - c.x) * nx + (y - c.y) * ny) / half;
        const float w = static_cast<float>(o.glare * std::exp(-d * d));
        row[x] += (cv::Vec3f::all(255.0f) - row[x]) * w;
      }
    }
  }
  if (o.blur_px > 0) cv::GaussianBlur(img, img, cv::Size(), o.blur_px);
  if (o.noise_sigma > 0) {
    cv::RNG rng(o.seed);
    cv::Mat3f noise(img.size());
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(o.noise_sigma));
    img += noise;
  }
  if (o.grey) {
    cv::Mat1f luma;
    cv::transform(img, luma, cv::Matx13f(0.114f, 0.587f, 0.299f));
    cv::merge(std::vector<cv::Mat>{luma, luma, luma}, img);
  }
  img.convertTo(p.image, CV_8UC3);  // saturates
  p.corners = box_corners(box);
  if (o.perspective > 0) {
    // a camera slightly off-axis: the top edge shrinks, the right side drops a little
    const double dx = o.perspective * p.image.cols, dy = o.perspective * p.image.rows;
    std::vector<cv::Point2f> from, to;
    const cv::Point2d shift[4] = {{0.3 * dx, -0.2 * dy}, {-0.1 * dx, -0.6 * dy}, {-0.8 * dx, 0.5 * dy}, {0.9 * dx, 0.9 * dy}};
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d c = p.corners[k];
      cv::Point2d moved = c + shift[k];
      moved.x = std::clamp(moved.x, 0.0, double(p.image.cols));
      moved.y = std::clamp(moved.y, 0.0, double(p.image.rows));
      from.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
      to.emplace_back(static_cast<float>(moved.x), static_cast<float>(moved.y));
      p.corners[k] = moved;
    }
    cv::Mat3b warped;
    cv::warpPerspective(p.image, warped, cv::getPerspectiveTransform(from, to), p.image.size(), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT,
                        fw + mw > 0 ? cv::Scalar(o.room_rgb[2], o.room_rgb[1], o.room_rgb[0])
                                    : cv::Scalar(background[2], background[1], background[0]));
    p.image = warped;
  }
  return p;
}

}  // namespace render
