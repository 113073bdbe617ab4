// Reading images with checks, so that a truncated or foreign file is an error, not a
// silently half-grey picture.
#pragma once
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "analysis/jpeg_decode.hpp"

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
// A colour image being read, with load_colour_image's checks and result, where a plain JPEG
// (not CMYK, upright) is decoded on a thread of its own while the caller uses the rows
// decoded so far: analyse rectifies a photo in bands behind the decoder. Any other image is
// decoded whole by the constructor. A file that cannot be read, or whose header is damaged,
// throws from the constructor; damage further in throws from finish(). `colour` says how a
// plain JPEG's half-resolution colour is brought to every pixel (jpeg_decode.hpp).
class IncomingImage {
 public:
  explicit IncomingImage(const std::filesystem::path& file, JpegColourUpsampling colour = JpegColourUpsampling::libjpeg);
  ~IncomingImage();  // waits for the decoding thread
  IncomingImage(const IncomingImage&) = delete;
  IncomingImage& operator=(const IncomingImage&) = delete;
  // The image, allocated at its full size; only rows [0, n) of the last await_rows(n) that
  // returned true are sure to be decoded.
  const cv::Mat3b& image() const;
  // Waits until rows [0, n) are decoded: true, or false once the decode has stopped short
  // (finish() throws its error).
  bool await_rows(int n);
  // The whole image as load_colour_image gives it (the share of fully transparent pixels and
  // a PNG's warnings, when asked for); throws the decode's error.
  cv::Mat3b finish(double* transparent_share = nullptr, std::vector<std::string>* warnings = nullptr);

 private:
  struct State;
  std::shared_ptr<State> state_;
};

// Reads an 8-bit single-channel image (a binary mask, say) with the same checks.
cv::Mat1b load_grey_image(const std::filesystem::path& file);

}  // namespace analysis
