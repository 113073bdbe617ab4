// The `photo` render style's camera faults, added to a shaded render on the CPU: an uneven
// light, a little optical blur, sensor noise and an optional slight perspective (the JPEG
// comes from the file name), and the box's walls and the room around it; optionally bloom
// (bright particles spilling light over their neighbours), glare (the lamp reflected on the
// front wall), a transparent species and a monochrome camera. Seeded, so the same frame and
// seed give the same photo.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace render {

struct PhotoOptions {
  double light_gradient = 0.25;  // the right edge this much darker than the left
  double blur_px = 0.7;          // Gaussian sigma
  double noise_sigma = 4.0;      // 8-bit units
  double perspective = 0.0;      // box corners moved inwards by up to this fraction of the image size
  // bloom: the light above 8-bit 180 spread by a Gaussian of bloom_px, this share of it added
  double bloom = 0.0, bloom_px = 3.0;
  // glare: a soft band across the wall, rising to the upper right through the lower interior,
  // pushed this share of the way to white at its middle (half-width 6 % of the larger side)
  double glare = 0.0;
  bool grey = false;             // a monochrome camera: every pixel its luma (BT.601)
  // transparent particles: the named species lets (1 - opacity) of what lies behind it
  // through, taken as the bed's colour around it (a Gaussian of two particle diameters) at
  // half its brightness; empty name: none
  std::string transparent;
  double opacity = 1.0;
  // the box as a camera sees it: the walls' edges and the floor as a grey frame around the
  // interior, the room beyond (a share of the interior's larger side each; 0: no frame)
  double frame = 0.03, margin = 0.03;
  std::array<std::uint8_t, 3> frame_rgb{150, 152, 156}, room_rgb{190, 186, 177};
  unsigned long seed = 1;
};

struct Photo {
  cv::Mat3b image;
  std::vector<cv::Point2d> corners;  // box interior BL, BR, TR, TL in `image` (for --corners)
};

// The corners of a box interior given as a rectangle (x, y of its top-left, width,
// height; pixels): BL, BR, TR, TL, the order --corners takes.
std::vector<cv::Point2d> box_corners(const cv::Rect2d& box_px);

// `box_px`: the box interior in the render (x, y of its top-left, width, height; pixels).
// `see_through` (with options.transparent): 255 where the shaded render shows the transparent
// species, and `particle_px` its particles' diameter in pixels.
Photo make_photo(const cv::Mat3b& shaded, const cv::Rect2d& box_px, const std::array<std::uint8_t, 3>& background,
                 const PhotoOptions& options, const cv::Mat1b& see_through = {}, double particle_px = 10);

}  // namespace render
