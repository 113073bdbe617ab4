#include "analysis/image_io.hpp"

#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <mutex>
#include <thread>
#include <iterator>
#include <optional>
#include <vector>

#include "analysis/jpeg_decode.hpp"
#include "analysis/png_decode.hpp"
#include "analysis/tiff_decode.hpp"
#include "core/error.hpp"

namespace analysis {
namespace {

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(2) << 30;  // 2 GiB

bool is_jpeg(const std::vector<unsigned char>& b) { return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF; }
bool is_png(const std::vector<unsigned char>& b) { return b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G'; }

// The width and height a PNG (IHDR) or JPEG (its first SOF segment) declares, read from the
// header before anything is decoded; nullopt for other formats or when none is found.
std::optional<std::pair<std::uint64_t, std::uint64_t>> declared_size(const std::vector<unsigned char>& b) {
  const auto be16 = [&](std::size_t i) { return std::uint64_t(b[i]) << 8 | b[i + 1]; };
  const auto be32 = [&](std::size_t i) { return be16(i) << 16 | be16(i + 2); };
  if (is_png(b) && b.size() >= 24 && b[12] == 'I' && b[13] == 'H' && b[14] == 'D' && b[15] == 'R')
    return std::pair{be32(16), be32(20)};
  if (!is_jpeg(b)) return std::nullopt;
  std::size_t i = 2;
  while (i + 3 < b.size()) {
    if (b[i] != 0xFF) return std::nullopt;
    while (i + 1 < b.size() && b[i + 1] == 0xFF) ++i;  // fill bytes
    if (i + 1 >= b.size()) return std::nullopt;
    const unsigned m = b[i + 1];
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) {  // markers without a length
      i += 2;
      continue;
    }
    if (m == 0xD9 || m == 0xDA || i + 3 >= b.size()) return std::nullopt;  // image data before any SOF
    const std::size_t len = be16(i + 2);
    const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof && i + 8 < b.size()) return std::pair{be16(i + 7), be16(i + 5)};
    i += 2 + len;
  }
  return std::nullopt;
}

// The most pixels an image may declare: SEGHEAP_MAX_IMAGE_PIXELS, else 250 million (a
// 20000 x 12500 photo; decoding one takes ~0.75 GB before any analysis).
std::uint64_t max_image_pixels() {
  if (const char* e = std::getenv("SEGHEAP_MAX_IMAGE_PIXELS")) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(e, &end, 10);
    if (end != e && *end == 0 && v > 0) return v;
    throw core::InputError("SEGHEAP_MAX_IMAGE_PIXELS", "expected a whole number of pixels > 0, not '" + std::string(e) + "'");
  }
  return 250'000'000;
}

std::vector<unsigned char> read_checked(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw core::InputError(name, "no such file");
  if (std::filesystem::is_directory(file, ec)) throw core::InputError(name, "is a folder, not an image");
  if (!std::filesystem::is_regular_file(file, ec)) throw core::InputError(name, "is not a regular file (a device or a pipe?)");
  const std::uintmax_t size = std::filesystem::file_size(file, ec);  // (uintmax_t(-1) on an error)
  if (size > kMaxFileBytes) throw core::InputError(name, "is larger than 2 GiB: not an image segheap reads");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::InputError(name, "cannot be read (permissions?)");
  // one read of the file's size (a byte at a time through istreambuf_iterator took 70-140 ms
  // for a 9 MB photo, as long as decoding it); what the file gained since is left unread
  std::vector<unsigned char> bytes(size);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (bytes.empty()) throw core::InputError(name, "is empty");
  const auto n = bytes.size();
  if (is_jpeg(bytes)) {
    // a JPEG ends with the EOI marker FF D9 (some writers pad a few zero bytes after it)
    std::size_t end = n;
    while (end > 2 && bytes[end - 1] == 0x00 && n - end < 64) --end;
    if (end < 2 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9)
      throw core::InputError(name, "truncated JPEG (no end-of-image marker)");
  } else if (is_png(bytes)) {
    static const unsigned char iend[] = {'I', 'E', 'N', 'D'};
    if (n < 12 || !std::equal(iend, iend + 4, bytes.end() - 8)) throw core::InputError(name, "truncated PNG (no IEND chunk)");
  }
  if (const auto size = declared_size(bytes)) {
    const auto [w, h] = *size;
    const std::uint64_t limit = max_image_pixels();
    if (w == 0 || h == 0) throw core::InputError(name, "declares an image of " + std::to_string(w) + " x " + std::to_string(h) + " px");
    if (w * h > limit)
      throw core::InputError(name, "declares " + std::to_string(w) + " x " + std::to_string(h) + " px, more than the " +
                                       std::to_string(limit) + " pixels segheap decodes (SEGHEAP_MAX_IMAGE_PIXELS raises it)");
  }
  return bytes;
}

cv::Mat decode(const std::vector<unsigned char>& bytes, const std::filesystem::path& file, bool grey,
               JpegColourUpsampling colour = JpegColourUpsampling::libjpeg) {
  if (is_jpeg(bytes)) return decode_jpeg(bytes, grey, file.string(), 0, colour);
  if (is_png(bytes)) return decode_png(bytes, grey, file.string()).image;
  if (is_tiff(bytes)) return decode_tiff(bytes, grey, file.string());
  throw core::InputError(file.string(), "not an image segheap reads (PNG, JPEG or TIFF)");
}

}  // namespace

namespace {

cv::Mat3b colour_from_bytes(const std::vector<unsigned char>& bytes, const std::filesystem::path& file, double* transparent_share,
                            std::vector<std::string>* warnings) {
  if (transparent_share) *transparent_share = 0;
  if (!is_png(bytes)) return decode(bytes, file, false);
  // a PNG: its colour as OpenCV reads it, the share of fully transparent pixels said (all of
  // them: nothing to analyse), and libpng's warnings passed on instead of printed
  DecodedPng png = decode_png(bytes, false, file.string());
  if (png.transparent_share >= 1) throw core::InputError(file.string(), "is fully transparent: no pixel to analyse");
  if (transparent_share) *transparent_share = png.transparent_share;
  if (warnings)
    for (auto& w : png.warnings) warnings->push_back(file.filename().string() + ": " + w);
  return png.image;
}

}  // namespace

cv::Mat3b load_colour_image(const std::filesystem::path& file, double* transparent_share, std::vector<std::string>* warnings) {
  return colour_from_bytes(read_checked(file), file, transparent_share, warnings);
}

struct IncomingImage::State {
  std::vector<unsigned char> bytes;
  std::filesystem::path file;
  cv::Mat3b image;
  double transparent_share = 0;
  std::vector<std::string> warnings;
  std::thread decoder;
  std::mutex mutex;
  std::condition_variable changed;
  bool sized = false, done = false;
  int rows = 0;
  std::exception_ptr error;
};

IncomingImage::IncomingImage(const std::filesystem::path& file, JpegColourUpsampling colour) : state_(std::make_shared<State>()) {
  State& st = *state_;
  st.bytes = read_checked(file);
  st.file = file;
  if (!is_jpeg(st.bytes)) {
    st.image = colour_from_bytes(st.bytes, file, &st.transparent_share, &st.warnings);
    st.sized = st.done = true;
    st.rows = st.image.rows;
    return;
  }
  st.decoder = std::thread([&st, colour] {
    std::exception_ptr error;
    try {
      const bool plain = decode_jpeg_rows(
          st.bytes, st.file.string(), st.image,
          [&st] {
            std::lock_guard<std::mutex> lock(st.mutex);
            st.sized = true;
            st.changed.notify_all();
          },
          [&st](int n) {
            std::lock_guard<std::mutex> lock(st.mutex);
            st.rows = n;
            st.changed.notify_all();
          },
          colour);
      if (!plain) {
        cv::Mat3b whole = decode(st.bytes, st.file, false, colour);
        std::lock_guard<std::mutex> lock(st.mutex);
        st.image = whole;
        st.sized = true;
        st.rows = whole.rows;
      }
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(st.mutex);
    st.error = error;
    st.done = true;
    st.changed.notify_all();
  });
  std::unique_lock<std::mutex> lock(st.mutex);
  st.changed.wait(lock, [&st] { return st.sized || st.done; });
  if (!st.sized) {  // the header was refused: nothing to use
    lock.unlock();
    st.decoder.join();
    std::rethrow_exception(st.error);
  }
}

IncomingImage::~IncomingImage() {
  if (state_->decoder.joinable()) state_->decoder.join();
}

const cv::Mat3b& IncomingImage::image() const { return state_->image; }

bool IncomingImage::await_rows(int n) {
  State& st = *state_;
  std::unique_lock<std::mutex> lock(st.mutex);
  st.changed.wait(lock, [&st, n] { return st.rows >= n || st.done; });
  return st.rows >= n;
}

cv::Mat3b IncomingImage::finish(double* transparent_share, std::vector<std::string>* warnings) {
  State& st = *state_;
  if (st.decoder.joinable()) st.decoder.join();
  if (st.error) std::rethrow_exception(st.error);
  if (transparent_share) *transparent_share = st.transparent_share;
  if (warnings) warnings->insert(warnings->end(), st.warnings.begin(), st.warnings.end());
  return st.image;
}

std::vector<unsigned char> read_image_bytes(const std::filesystem::path& file) { return read_checked(file); }

cv::Mat3b decode_colour_preview(const std::vector<unsigned char>& bytes, const std::filesystem::path& file, int min_width) {
  if (is_jpeg(bytes)) return decode_jpeg(bytes, false, file.string(), min_width);
  return colour_from_bytes(bytes, file, nullptr, nullptr);
}

cv::Mat3b load_colour_preview(const std::filesystem::path& file, int min_width) {
  return decode_colour_preview(read_checked(file), file, min_width);
}

cv::Mat1b load_grey_image(const std::filesystem::path& file) {
  cv::Mat img = decode(read_checked(file), file, true);
  return img;
}

}  // namespace analysis
