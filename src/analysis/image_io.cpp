#include "analysis/image_io.hpp"

#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/error.hpp"

namespace analysis {
namespace {

std::vector<unsigned char> read_checked(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw core::InputError(name, "no such file");
  if (std::filesystem::is_directory(file, ec)) throw core::InputError(name, "is a folder, not an image");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::InputError(name, "cannot be read (permissions?)");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw core::InputError(name, "is empty");
  const auto n = bytes.size();
  if (n >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    // a JPEG ends with the EOI marker FF D9 (some writers pad a few zero bytes after it)
    std::size_t end = n;
    while (end > 2 && bytes[end - 1] == 0x00 && n - end < 64) --end;
    if (end < 2 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9)
      throw core::InputError(name, "truncated JPEG (no end-of-image marker)");
  } else if (n >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G') {
    static const unsigned char iend[] = {'I', 'E', 'N', 'D'};
    if (n < 12 || !std::equal(iend, iend + 4, bytes.end() - 8)) throw core::InputError(name, "truncated PNG (no IEND chunk)");
  }
  return bytes;
}

cv::Mat decode(const std::filesystem::path& file, int flags) {
  const auto bytes = read_checked(file);
  cv::Mat img;
  try {
    img = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty()) throw core::InputError(file.string(), "not an image OpenCV can decode (PNG, JPEG, TIFF, BMP, ...)");
  return img;
}

}  // namespace

cv::Mat3b load_colour_image(const std::filesystem::path& file) {
  cv::Mat img = decode(file, cv::IMREAD_COLOR);
  return img;
}

cv::Mat1b load_grey_image(const std::filesystem::path& file) {
  cv::Mat img = decode(file, cv::IMREAD_GRAYSCALE);
  return img;
}

}  // namespace analysis
