#include "analysis/png_decode.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace analysis {
namespace {

struct Reader {
  const std::vector<unsigned char>* bytes = nullptr;
  std::size_t at = 0;
  std::string error;
  std::vector<std::string> warnings;
};

void on_error(png_structp png, png_const_charp message) {
  auto* r = static_cast<Reader*>(png_get_error_ptr(png));
  r->error = message;
  std::longjmp(png_jmpbuf(png), 1);
}

void on_warning(png_structp png, png_const_charp message) {
  static_cast<Reader*>(png_get_error_ptr(png))->warnings.push_back(std::string("PNG: ") + message);
}

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (r->at + n > r->bytes->size()) png_error(png, "file ends inside a chunk");
  std::memcpy(out, r->bytes->data() + r->at, n);
  r->at += n;
}

}  // namespace

DecodedPng decode_png(const std::vector<unsigned char>& bytes, bool grey, const std::string& where) {
  Reader reader;
  reader.bytes = &bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &reader, on_error, on_warning);
  if (!png) throw core::InputError(where, "cannot start the PNG decoder");
  png_infop info = png_create_info_struct(png);
  // (declared before the setjmp: what a longjmp leaves behind must not be a non-trivial object
  // created after it)
  cv::Mat rgba;
  std::vector<png_bytep> rows;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    throw core::InputError(where, "damaged PNG: " + (reader.error.empty() ? std::string("cannot be decoded") : reader.error));
  }
  png_set_read_fn(png, &reader, read_bytes);
  png_read_info(png, info);
  const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (depth == 16) png_set_strip_16(png);
  if (!(type & PNG_COLOR_MASK_COLOR) && type != PNG_COLOR_TYPE_PALETTE) png_set_gray_to_rgb(png);
  png_set_bgr(png);
  png_set_filler(png, 0xFF, PNG_FILLER_AFTER);  // every row B, G, R, A
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
  rgba.create(h, w, CV_8UC4);
  rows.resize(std::size_t(h));
  for (int y = 0; y < h; ++y) rows[std::size_t(y)] = rgba.ptr(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);

  DecodedPng out;
  out.warnings = std::move(reader.warnings);
  std::vector<cv::Mat> planes;
  cv::split(rgba, planes);
  out.transparent_share = double(planes[3].total() - std::size_t(cv::countNonZero(planes[3]))) / double(planes[3].total());
  cv::cvtColor(rgba, out.image, grey ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGRA2BGR);
  return out;
}

}  // namespace analysis
