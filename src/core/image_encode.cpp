#include "core/image_encode.hpp"

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <jpeglib.h>
#include <zlib.h>
#include <vector>

#include "core/error.hpp"

namespace core {
namespace {

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};
void jpeg_fail(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

void put_be32(std::string& out, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) out.push_back(static_cast<char>(v >> (8 * k)));
}
void put_chunk(std::string& out, const char* type, const std::string& data) {
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t at = out.size();
  out.append(type, 4);
  out += data;
  put_be32(out, static_cast<std::uint32_t>(crc32_z(0, reinterpret_cast<const Bytef*>(out.data() + at), out.size() - at)));
}

// Rows [a, b) with PNG's "up" filter, channels in PNG's order, deflated as a raw stream that
// ends in a sync flush (the image's last part: in the final block) so that parts join.
struct DeflatedRows {
  std::string bytes;
  uLong adler = 1;
  std::size_t raw_size = 0;
  bool ok = false;
};
DeflatedRows deflate_rows(const cv::Mat& image, int a, int b, bool last) {
  const int ch = image.channels();
  const std::size_t stride = static_cast<std::size_t>(image.cols) * ch;
  std::vector<unsigned char> raw(static_cast<std::size_t>(b - a) * (stride + 1));
  int order[4] = {0, 1, 2, 3};
  if (ch >= 3) order[0] = 2, order[2] = 0;  // OpenCV keeps blue first
  for (int y = a; y < b; ++y) {
    unsigned char* o = raw.data() + static_cast<std::size_t>(y - a) * (stride + 1);
    const unsigned char* cur = image.ptr<unsigned char>(y);
    const unsigned char* prev = y > 0 ? image.ptr<unsigned char>(y - 1) : nullptr;
    *o++ = 2;  // up
    for (std::size_t x = 0; x < stride; x += ch)
      for (int c = 0; c < ch; ++c)
        o[x + c] = static_cast<unsigned char>(cur[x + order[c]] - (prev ? prev[x + order[c]] : 0));
  }
  DeflatedRows d;
  d.raw_size = raw.size();
  d.adler = adler32_z(1, raw.data(), raw.size());
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) return d;
  d.bytes.resize(deflateBound(&z, raw.size()) + 64);
  z.next_in = raw.data();
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = reinterpret_cast<Bytef*>(d.bytes.data());
  z.avail_out = static_cast<uInt>(d.bytes.size());
  const int r = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  d.ok = (last ? r == Z_STREAM_END : r == Z_OK) && z.avail_in == 0;
  d.bytes.resize(z.total_out);
  deflateEnd(&z);
  return d;
}

}  // namespace

std::string encode_png(const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw RunError("PNG encoding: an 8-bit image of 1, 3 or 4 channels was expected");
  if (image.empty()) throw RunError("PNG encoding: the image is empty");
  // the "up" filter and run-length deflate at level 1: on segheap's pictures (flat-colour
  // renders and overlays, photo-style renders) 2-3x faster than libpng's adaptive filters, and
  // the files no larger (bench/RESULTS.md, 2026-12-20). Written here rather than by libpng so
  // that bands of rows deflate in parallel and join into one stream (as pigz does): a 1910 x
  // 2000 render in half the time on two cores.
  const int parts = std::clamp(image.rows / 128, 1, 8);
  std::vector<DeflatedRows> d(static_cast<std::size_t>(parts));
#pragma omp parallel for schedule(dynamic, 1)
  for (int p = 0; p < parts; ++p)
    d[std::size_t(p)] = deflate_rows(image, int(std::int64_t(image.rows) * p / parts), int(std::int64_t(image.rows) * (p + 1) / parts),
                                     p == parts - 1);
  std::string idat{'\x78', '\x01'};  // zlib: deflate, 32 KB window, fastest
  uLong adler = d[0].adler;
  for (std::size_t p = 0; p < d.size(); ++p) {
    if (!d[p].ok) throw RunError("PNG encoding failed: zlib could not deflate the image");
    idat += d[p].bytes;
    if (p > 0) adler = adler32_combine(adler, d[p].adler, static_cast<z_off_t>(d[p].raw_size));
  }
  put_be32(idat, static_cast<std::uint32_t>(adler));
  std::string out("\x89PNG\r\n\x1a\n", 8), ihdr;
  put_be32(ihdr, static_cast<std::uint32_t>(image.cols));
  put_be32(ihdr, static_cast<std::uint32_t>(image.rows));
  const char type = image.channels() == 1 ? 0 : image.channels() == 3 ? 2 : 6;  // grey, RGB, RGBA
  ihdr += std::string{'\x08', type, '\0', '\0', '\0'};  // 8 bits, deflate, adaptive filters, no interlace
  put_chunk(out, "IHDR", ihdr);
  put_chunk(out, "IDAT", idat);
  put_chunk(out, "IEND", std::string());
  return out;
}

std::string encode_jpeg(const cv::Mat& image, int quality, bool full_colour) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw RunError("JPEG encoding: an 8-bit grey or colour image was expected");
  jpeg_compress_struct c{};
  JpegError err{};
  c.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_fail;
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  std::vector<unsigned char> row(static_cast<std::size_t>(image.cols) * image.channels());
  if (setjmp(err.jump)) {
    jpeg_destroy_compress(&c);
    std::free(buf);
    throw RunError(std::string("JPEG encoding failed: ") + err.message);
  }
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, &buf, &size);
  c.image_width = static_cast<JDIMENSION>(image.cols);
  c.image_height = static_cast<JDIMENSION>(image.rows);
  c.input_components = image.channels();
  c.in_color_space = image.channels() == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, std::clamp(quality, 1, 100), TRUE);
  if (full_colour && image.channels() == 3) c.comp_info[0].h_samp_factor = c.comp_info[0].v_samp_factor = 1;
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    const unsigned char* src = image.ptr<unsigned char>(static_cast<int>(c.next_scanline));
    if (image.channels() == 3)
      for (int x = 0; x < image.cols; ++x) row[3 * x] = src[3 * x + 2], row[3 * x + 1] = src[3 * x + 1], row[3 * x + 2] = src[3 * x];
    else
      std::copy(src, src + image.cols, row.begin());
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&c, rows, 1);
  }
  jpeg_finish_compress(&c);
  std::string out(reinterpret_cast<const char*>(buf), size);
  jpeg_destroy_compress(&c);
  std::free(buf);
  return out;
}

std::string encode_image(const cv::Mat& image, const std::string& extension, int jpeg_quality, bool jpeg_full_colour) {
  std::string ext = extension;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".png") return encode_png(image);
  if (ext == ".jpg" || ext == ".jpeg") return encode_jpeg(image, jpeg_quality, jpeg_full_colour);
  throw InputError("--out", "images are written as .png or .jpg, not '" + extension + "'");
}

}  // namespace core
