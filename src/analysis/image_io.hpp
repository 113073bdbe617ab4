// Reading images with checks, so that a truncated or foreign file is an error, not a
// silently half-grey picture.
#pragma once
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace analysis {

// Reads a colour image (8-bit BGR). Throws core::InputError naming the file when it is
// missing, empty, truncated (JPEG without its end marker, PNG without IEND) or not an image.
// A PNG whose every pixel is fully transparent is refused; `transparent_share`, when given,
// receives the share of fully transparent pixels (0 without an alpha channel). Their colour
// is analysed as it is: exclude them with a region of interest. A PNG's decoder warnings
// (a damaged ancillary chunk: the pixels are whole) go to `warnings` when given, "FILE: PNG: ...".
cv::Mat3b load_colour_image(const std::filesystem::path& file, double* transparent_share = nullptr,
                            std::vector<std::string>* warnings = nullptr);
// Reads an 8-bit single-channel image (a binary mask, say) with the same checks.
cv::Mat1b load_grey_image(const std::filesystem::path& file);

}  // namespace analysis
