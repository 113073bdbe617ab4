// PNG decoding with libpng directly, so that libpng prints nothing: OpenCV's reader lets it
// write its warnings ("libpng warning: tEXt: CRC error") to stderr, ahead of segheap's own
// lines. A damaged ancillary chunk leaves the pixels whole: it comes back as a warning for
// result.json and the terminal; damage to the pixels is an error.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace analysis {

struct DecodedPng {
  cv::Mat image;                      // 8-bit BGR, or one channel (grey)
  double transparent_share = 0;       // pixels with alpha 0 (an alpha channel or tRNS)
  std::vector<std::string> warnings;  // libpng's, as "PNG: ..." lines
};

// As OpenCV's reader decodes (16-bit samples to their high byte, palette and low-bit grey
// expanded, grey copied to three channels or colour turned grey as cv::cvtColor does, alpha
// dropped, no gamma correction). Throws core::InputError(where, libpng's message).
DecodedPng decode_png(const std::vector<unsigned char>& bytes, bool grey, const std::string& where);

}  // namespace analysis
