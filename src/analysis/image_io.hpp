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
// A colour image to look at, at least `min_width` px wide where it is wider: a JPEG is
// decoded at the smallest of libjpeg's 1/2, 1/4 and 1/8 scales that keeps that width (a
// 6000 px photo in a tenth of the time of the whole), any other image whole. Same checks.
cv::Mat3b load_colour_preview(const std::filesystem::path& file, int min_width);
// The same in two steps, for a caller that needs the file's bytes as well: the bytes with
// load_colour_image's checks (missing, empty, truncated, too large), then the preview.
std::vector<unsigned char> read_image_bytes(const std::filesystem::path& file);
cv::Mat3b decode_colour_preview(const std::vector<unsigned char>& bytes, const std::filesystem::path& file, int min_width);
// Reads an 8-bit single-channel image (a binary mask, say) with the same checks.
cv::Mat1b load_grey_image(const std::filesystem::path& file);

}  // namespace analysis
