// Calibration: how image pixels map to millimetres in the box frame, and the region of
// interest. After calibrate() the analysed image is metric and fronto-parallel: x right,
// image rows down, `origin_px` the box interior's bottom-left corner.
#pragma once
#include <functional>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/colour_profile.hpp"

namespace analysis {

// What a render's sidecar (IMAGE.json beside IMAGE.png) carries; see DESIGN.md.
struct Sidecar {
  std::string view;
  double mm_per_px = 0;
  cv::Point2d origin_px;          // box bottom-left (x = 0, z = 0) in pixels
  std::optional<cv::Size2d> box_mm;
  ColourProfile profile;          // exact species colours and background from the render
};
// The sidecar of `image` (same stem, .json), if there is one; throws on a malformed one.
std::optional<Sidecar> find_sidecar(const std::filesystem::path& image);

// A region of interest as a polygon in input-image pixels (a circle becomes a 360-gon).
struct Roi {
  std::vector<cv::Point2d> polygon;
  std::string description;  // as the user gave it, for the report
};
// Parses "circle:CX,CY,R" or "polygon:x,y;x,y;..." (the --roi option).
Roi parse_roi(const std::string& text);

struct CalibrationRequest {
  std::optional<double> mm_per_px;
  std::optional<cv::Point2d> origin_px;        // with mm_per_px only; default: image bottom-left
  std::optional<std::vector<cv::Point2d>> corners;  // box interior: BL, BR, TR, TL
  bool auto_corners = false;                   // find the corners in the image (box_corners.hpp)
  std::optional<cv::Size2d> box_mm;            // with corners
  std::optional<Roi> roi;
  const Sidecar* sidecar = nullptr;
  // For an input still being decoded (IncomingImage::await_rows): returns once rows [0, n)
  // are in, false if they never will be. The rectification waits on it band by band.
  std::function<bool(int)> await_rows;
};

struct Calibration {
  std::string method;              // "mm-per-px", "corners" or "sidecar"
  double mm_per_px = 0;
  cv::Point2d origin_px;           // in the analysed (rectified) image
  std::optional<cv::Size2d> box_mm;
  std::optional<cv::Matx33d> homography;  // input -> analysed image, when rectified
  std::string roi_description;     // "box interior", "whole image" or the user's ROI
};

struct Calibrated {
  cv::Mat3b image;   // analysed image (rectified when corners were given)
  cv::Mat1b roi;     // 255 = analysed
  Calibration calibration;
};

// Applies the request to `input`; throws core::InputError naming the option on bad values
// (corners outside the image, non-positive scale, degenerate corner quadrilateral, ...).
Calibrated calibrate(const cv::Mat3b& input, const CalibrationRequest& request);
// The same geometric transform for a label or mask image (nearest neighbour).
cv::Mat1b warp_like(const cv::Mat1b& input, const Calibration& calibration, cv::Size analysed_size);

}  // namespace analysis
