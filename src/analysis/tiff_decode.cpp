#include "analysis/tiff_decode.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <tiffio.h>

#include "core/error.hpp"

namespace analysis {
namespace {

// the bytes as a read-only file for TIFFClientOpen
struct Memory {
  const std::vector<unsigned char>* bytes;
  toff_t pos = 0;
};
tsize_t mem_read(thandle_t h, tdata_t buf, tsize_t n) {
  auto* m = static_cast<Memory*>(h);
  const toff_t left = m->bytes->size() > m->pos ? m->bytes->size() - m->pos : 0;
  const auto k = static_cast<tsize_t>(std::min<toff_t>(left, static_cast<toff_t>(n)));
  std::memcpy(buf, m->bytes->data() + m->pos, static_cast<std::size_t>(k));
  m->pos += static_cast<toff_t>(k);
  return k;
}
tsize_t mem_write(thandle_t, tdata_t, tsize_t) { return 0; }
toff_t mem_seek(thandle_t h, toff_t off, int whence) {
  auto* m = static_cast<Memory*>(h);
  const toff_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : m->bytes->size();
  m->pos = base + off;
  return m->pos;
}
int mem_close(thandle_t) { return 0; }
toff_t mem_size(thandle_t h) { return static_cast<Memory*>(h)->bytes->size(); }
int mem_map(thandle_t, tdata_t*, toff_t*) { return 0; }
void mem_unmap(thandle_t, tdata_t, toff_t) {}

thread_local std::string last_error;
void on_error(const char*, const char* fmt, va_list ap) {
  char b[512];
  std::vsnprintf(b, sizeof b, fmt, ap);
  last_error = b;
}
void on_warning(const char*, const char*, va_list) {}

}  // namespace

bool is_tiff(const std::vector<unsigned char>& b) {
  return b.size() >= 4 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) || (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42));
}

cv::Mat decode_tiff(const std::vector<unsigned char>& bytes, bool grey, const std::string& where) {
  TIFFSetErrorHandler(on_error);
  TIFFSetWarningHandler(on_warning);
  last_error.clear();
  Memory m{&bytes};
  TIFF* t = TIFFClientOpen(where.c_str(), "rm", &m, mem_read, mem_write, mem_seek, mem_close, mem_size, mem_map, mem_unmap);
  if (!t) throw core::InputError(where, "damaged TIFF (" + (last_error.empty() ? std::string("unreadable header") : last_error) + ")");
  std::uint32_t w = 0, h = 0;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h);
  if (w == 0 || h == 0 || std::uint64_t(w) * h > (std::uint64_t(1) << 31)) {
    TIFFClose(t);
    throw core::InputError(where, "TIFF of " + std::to_string(w) + " x " + std::to_string(h) + " px");
  }
  std::vector<std::uint32_t> rgba(std::size_t(w) * h);
  const int ok = TIFFReadRGBAImageOriented(t, w, h, rgba.data(), ORIENTATION_TOPLEFT, 0);
  TIFFClose(t);
  if (!ok) throw core::InputError(where, "TIFF libtiff cannot decode (" + (last_error.empty() ? std::string("unsupported layout") : last_error) + ")");
  cv::Mat out(static_cast<int>(h), static_cast<int>(w), grey ? CV_8UC1 : CV_8UC3);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      const std::uint32_t p = rgba[std::size_t(y) * w + x];
      const unsigned char r = TIFFGetR(p), g = TIFFGetG(p), b = TIFFGetB(p);
      if (grey) out.at<unsigned char>(int(y), int(x)) = static_cast<unsigned char>((299 * r + 587 * g + 114 * b + 500) / 1000);
      else out.at<cv::Vec3b>(int(y), int(x)) = cv::Vec3b(b, g, r);
    }
  return out;
}

}  // namespace analysis
