// TIFF images (ImageJ's species masks, microscope and camera exports) read by libtiff: any
// layout libtiff can turn into RGBA (bilevel, grey, palette, RGB; strips or tiles), as BGR or
// grey. libtiff's messages become the error's text instead of lines on the terminal.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace analysis {

bool is_tiff(const std::vector<unsigned char>& bytes);
// core::InputError(where, ...) for a damaged or unsupported TIFF.
cv::Mat decode_tiff(const std::vector<unsigned char>& bytes, bool grey, const std::string& where);

}  // namespace analysis
