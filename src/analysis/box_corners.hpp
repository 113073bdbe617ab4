// `--corners auto`: the box interior found in a photo. Inside the box are the dark backing
// and the heap (textured: particles of two colours); the walls, the frame and the room
// around them are bright and smooth. A coarse outline of the dark-or-textured region gives
// four sides; each is then found on the full image as the first clear grey-level step coming
// in from outside, to a tenth of a pixel, and fitted by a line; the corners are where the
// lines meet. A box is refused, never analysed silently, unless:
// - the region is one piece covering at least 10 % of the image and 97-103 % of its
//   quadrilateral (no heap spilling out, no wall cut away);
// - every side has a clear edge along it, straight to within kMaxSideRms;
// - the quadrilateral is convex and inside the image.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>


namespace analysis {

struct FoundBox {
  std::vector<cv::Point2d> corners;  // bottom-left, bottom-right, top-right, top-left (input pixels)
  std::vector<double> side_rms_px;   // per side: bottom, right, top, left
  double fill = 0;                   // region area / quadrilateral area
  std::string text() const;          // "x,y;x,y;x,y;x,y", for --corners
};

// Throws core::InputError("--corners", why) when no box is found with confidence.
FoundBox find_box_corners(const cv::Mat3b& image);

}  // namespace analysis
