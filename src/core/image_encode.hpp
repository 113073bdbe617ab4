// PNG files written by segheap (zlib) and JPEG files by libjpeg directly: segheap's only image outputs
// (renders, overlays, maps, the report's pictures). OpenCV's codec module would load some
// 140 shared libraries (GDAL, GDCM, ...) into every process for formats segheap never writes.
#pragma once
#include <string>

#include <opencv2/core.hpp>

namespace core {

// image: 8-bit, 1 (grey), 3 (BGR) or 4 (BGRA) channels. zlib level 1, as fast renders want.
std::string encode_png(const cv::Mat& image);
// image: 8-bit grey or BGR; quality 1-100. The colour is kept at half resolution across and
// down (4:2:0, as cameras write it), or with full_colour at every pixel (4:4:4).
std::string encode_jpeg(const cv::Mat& image, int quality, bool full_colour = false);
// By the file's extension (.png, .jpg, .jpeg, any case); core::InputError("--out") otherwise.
std::string encode_image(const cv::Mat& image, const std::string& extension, int jpeg_quality = 95, bool jpeg_full_colour = false);

}  // namespace core
