#include "analysis/jpeg_decode.hpp"

#include <vector>

#include <algorithm>
#include <functional>
#include <csetjmp>
#include <cstdio>
// jpeglib.h needs FILE and size_t declared first
#include <jpeglib.h>

#include <opencv2/core.hpp>

#include "analysis/guided_colour.hpp"
#include "core/error.hpp"

namespace analysis {
namespace {

struct ErrorManager {
  jpeg_error_mgr base;  // first: libjpeg's callbacks get a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
  bool failed = false;
};

// errors and warnings alike end the decode (longjmp back out of libjpeg's C frames; no C++
// object lives between the setjmp and here)
void stop(j_common_ptr info) {
  auto* e = reinterpret_cast<ErrorManager*>(info->err);
  (*info->err->format_message)(info, e->message);
  e->failed = true;
  std::longjmp(e->jump, 1);
}
void on_message(j_common_ptr info, int level) {
  if (level < 0) stop(info);  // a warning: corrupt data libjpeg would paper over
}
void no_output(j_common_ptr) {}
// libjpeg's messages to `err`: any warning or error ends the decode
void attach(jpeg_decompress_struct& info, ErrorManager& err) {
  info.err = jpeg_std_error(&err.base);
  err.base.error_exit = stop;
  err.base.emit_message = on_message;
  err.base.output_message = no_output;
}

// EXIF orientation (tag 0x0112 of IFD0 in the APP1 "Exif" segment), 1 when absent
int exif_orientation(const std::vector<unsigned char>& b) {
  std::size_t i = 2;
  while (i + 4 <= b.size() && b[i] == 0xFF) {
    const unsigned marker = b[i + 1];
    if (marker == 0xDA || marker == 0xD9) break;  // image data: no EXIF before it
    const std::size_t len = std::size_t(b[i + 2]) << 8 | b[i + 3];
    const std::size_t seg = i + 4, end = std::min(b.size(), i + 2 + len);
    if (marker == 0xE1 && end >= seg + 14 && std::equal(b.begin() + long(seg), b.begin() + long(seg) + 6, "Exif\0\0")) {
      const std::size_t t = seg + 6;  // TIFF header
      const bool le = b[t] == 'I';
      const auto u16 = [&](std::size_t p) -> unsigned { return p + 2 > end ? 0 : le ? b[p] | b[p + 1] << 8 : b[p] << 8 | b[p + 1]; };
      const auto u32 = [&](std::size_t p) -> std::size_t { return std::size_t(u16(p + (le ? 2 : 0))) << 16 | u16(p + (le ? 0 : 2)); };
      const std::size_t ifd = t + u32(t + 4);
      const unsigned n = u16(ifd);
      for (unsigned k = 0; k < n; ++k) {
        const std::size_t e = ifd + 2 + 12 * std::size_t(k);
        if (e + 12 > end) break;
        if (u16(e) == 0x0112) {
          const unsigned v = u16(e + 8);
          return v >= 1 && v <= 8 ? int(v) : 1;
        }
      }
      return 1;
    }
    i += 2 + len;
  }
  return 1;
}

// turns the decoded pixels upright as OpenCV's reader does for each EXIF orientation
void apply_orientation(cv::Mat& m, int orientation) {
  switch (orientation) {
    case 2: cv::flip(m, m, 1); break;
    case 3: cv::flip(m, m, -1); break;
    case 4: cv::flip(m, m, 0); break;
    case 5: cv::transpose(m, m); break;
    case 6: cv::transpose(m, m), cv::flip(m, m, 1); break;
    case 7: cv::transpose(m, m), cv::flip(m, m, -1); break;
    case 8: cv::transpose(m, m), cv::flip(m, m, 0); break;
    default: break;
  }
}

// A YCbCr JPEG whose colour is sampled at half resolution across, down or both (4:2:0, 4:2:2,
// 4:4:0), both colour planes alike: what guided_colour.hpp upsamples
bool colour_halved(const jpeg_decompress_struct& info) {
  if (info.num_components != 3 || info.jpeg_color_space != JCS_YCbCr) return false;
  const auto& c = info.comp_info;
  if (c[1].h_samp_factor != 1 || c[1].v_samp_factor != 1 || c[2].h_samp_factor != 1 || c[2].v_samp_factor != 1) return false;
  return c[0].h_samp_factor <= 2 && c[0].v_samp_factor <= 2 && c[0].h_samp_factor * c[0].v_samp_factor > 1;
}

// decode_jpeg_rows as stored, whatever its EXIF orientation
bool decode_stored_rows(const std::vector<unsigned char>& bytes, const std::string& where, cv::Mat3b& image,
                        const std::function<void()>& sized, const std::function<void(int)>& rows_done, JpegColourUpsampling colour) {
  jpeg_decompress_struct info{};
  ErrorManager err;
  attach(info, err);
  volatile bool plain = false;  // (set between setjmp and a longjmp back to it)
  unsigned char* rows[16];
  // the guided path's planes and row pointers: declared out here, as a longjmp from libjpeg
  // must not leave a C++ object of its own frame behind
  JpegPlanes planes;
  std::vector<JSAMPROW> to_y, to_cb, to_cr;
  if (setjmp(err.jump) == 0) {
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&info, TRUE);
    plain = info.jpeg_color_space != JCS_CMYK && info.jpeg_color_space != JCS_YCCK;
    if (plain && colour == JpegColourUpsampling::guided && colour_halved(info)) {
      // the planes as stored, a row of MCUs at a time, and the rows whose colour samples are
      // all read brought to full resolution behind them
      info.raw_data_out = TRUE;
      info.out_color_space = JCS_YCbCr;
      jpeg_start_decompress(&info);
      const jpeg_component_info* c = info.comp_info;
      const int h = c[0].h_samp_factor, v = c[0].v_samp_factor, band = v * DCTSIZE;
      const int imcu_rows = int(info.total_iMCU_rows);
      // (an MCU holds one block of each colour plane; libjpeg may write a whole MCU past the
      // picture's edge, so each plane gets one more)
      const int mcus_across = int(c[1].width_in_blocks);
      planes.width = int(info.output_width), planes.height = int(info.output_height);
      planes.across = h, planes.down = v;
      planes.y.create(imcu_rows * band, (mcus_across + 1) * h * DCTSIZE);
      planes.cb.create(imcu_rows * DCTSIZE, (mcus_across + 1) * DCTSIZE);
      planes.cr.create(imcu_rows * DCTSIZE, (mcus_across + 1) * DCTSIZE);
      to_y.resize(std::size_t(band)), to_cb.resize(DCTSIZE), to_cr.resize(DCTSIZE);
      image.create(planes.height, planes.width);
      sized();
      int done = 0;
      for (int k = 0; k < imcu_rows; ++k) {
        for (int r = 0; r < band; ++r) to_y[std::size_t(r)] = planes.y.ptr<unsigned char>(k * band + r);
        for (int r = 0; r < DCTSIZE; ++r)
          to_cb[std::size_t(r)] = planes.cb.ptr<unsigned char>(k * DCTSIZE + r), to_cr[std::size_t(r)] = planes.cr.ptr<unsigned char>(k * DCTSIZE + r);
        JSAMPARRAY three[3] = {to_y.data(), to_cb.data(), to_cr.data()};
        if (jpeg_read_raw_data(&info, three, JDIMENSION(band)) == 0) break;  // (a suspended source: not with memory)
        const bool last = k + 1 == imcu_rows;
        int upto = std::min(planes.height, (k + 1) * band);
        while (!last && upto > done && colour_rows_needed(planes, upto) > (k + 1) * DCTSIZE) --upto;
        if (upto > done) {
          guided_colour_rows(planes, done, upto, image);
          done = upto;
          rows_done(done);
        }
      }
      jpeg_finish_decompress(&info);
    } else if (plain) {
      info.out_color_space = JCS_EXT_BGR;
      jpeg_start_decompress(&info);
      image.create(int(info.output_height), int(info.output_width));
      sized();
      // a group of rows at a time (libjpeg hands out up to rec_outbuf_height per call)
      while (info.output_scanline < info.output_height) {
        const int y = int(info.output_scanline), n = std::min(16, int(info.output_height) - y);
        for (int k = 0; k < n; ++k) rows[k] = image.ptr<unsigned char>(y + k);
        int got = 0;
        while (got < n) got += int(jpeg_read_scanlines(&info, rows + got, JDIMENSION(n - got)));
        rows_done(y + n);
      }
      jpeg_finish_decompress(&info);
    }
  }
  jpeg_destroy_decompress(&info);
  if (err.failed) throw core::InputError(where, std::string("damaged JPEG (") + err.message + ")");
  return plain;
}
}  // namespace

bool decode_jpeg_rows(const std::vector<unsigned char>& bytes, const std::string& where, cv::Mat3b& image,
                      const std::function<void()>& sized, const std::function<void(int)>& rows_done, JpegColourUpsampling colour) {
  if (exif_orientation(bytes) != 1) return false;
  return decode_stored_rows(bytes, where, image, sized, rows_done, colour);
}

std::optional<JpegHeader> read_jpeg_header(const std::filesystem::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return std::nullopt;
  jpeg_decompress_struct info{};
  ErrorManager err;
  attach(info, err);
  std::optional<JpegHeader> header;  // (set only after the last libjpeg call that may jump back)
  if (setjmp(err.jump) == 0) {
    jpeg_create_decompress(&info);
    jpeg_stdio_src(&info, f);
    if (jpeg_read_header(&info, TRUE) == JPEG_HEADER_OK) {
      JpegHeader h;
      for (int c = 0; c < info.num_components; ++c)
        h.components.push_back({info.comp_info[c].h_samp_factor, info.comp_info[c].v_samp_factor, info.comp_info[c].quant_tbl_no});
      for (int t = 0; t < 4; ++t)
        if (const JQUANT_TBL* q = info.quant_tbl_ptrs[t]) {
          std::copy(q->quantval, q->quantval + 64, h.tables[std::size_t(t)].begin());  // libjpeg keeps them in natural order
          h.have_table[std::size_t(t)] = true;
        }
      header = std::move(h);
    }
  }
  jpeg_destroy_decompress(&info);
  std::fclose(f);
  if (err.failed) return std::nullopt;
  return header;
}

cv::Mat decode_jpeg(const std::vector<unsigned char>& bytes, bool grey, const std::string& where, int min_width,
                    JpegColourUpsampling colour) {
  const int orientation = exif_orientation(bytes);
  if (colour == JpegColourUpsampling::guided && !grey && min_width <= 0) {
    cv::Mat3b stored;
    if (decode_stored_rows(bytes, where, stored, [] {}, [](int) {}, colour)) {
      cv::Mat upright = stored;
      apply_orientation(upright, orientation);
      return upright;
    }
  }
  jpeg_decompress_struct info{};
  ErrorManager err;
  attach(info, err);
  cv::Mat image;
  unsigned char* row = nullptr;
  if (setjmp(err.jump) == 0) {
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&info, TRUE);
    if (min_width > 0) {
      // EXIF orientations 5-8 turn the picture a quarter: its upright width is the stored height
      const unsigned upright_width = orientation >= 5 ? info.image_height : info.image_width;
      for (unsigned denom : {8u, 4u, 2u})
        if ((upright_width + denom - 1) / denom >= unsigned(min_width)) {
          info.scale_num = 1;
          info.scale_denom = denom;
          break;
        }
    }
    const bool cmyk = info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK;
    if (cmyk) {
      // printing-press JPEGs: CMYK as Adobe writes it (inverted), R = C K / 255 and so on
      info.out_color_space = JCS_CMYK;
      jpeg_start_decompress(&info);
      image.create(int(info.output_height), int(info.output_width), grey ? CV_8UC1 : CV_8UC3);
      std::vector<unsigned char> line(std::size_t(info.output_width) * 4);
      unsigned char* lp = line.data();
      while (info.output_scanline < info.output_height) {
        const int y = int(info.output_scanline);
        jpeg_read_scanlines(&info, &lp, 1);
        for (int x = 0; x < image.cols; ++x) {
          const unsigned k = line[4 * x + 3];
          const unsigned char r = static_cast<unsigned char>(line[4 * x] * k / 255), g = static_cast<unsigned char>(line[4 * x + 1] * k / 255),
                              b = static_cast<unsigned char>(line[4 * x + 2] * k / 255);
          if (grey) image.at<unsigned char>(y, x) = static_cast<unsigned char>((299 * r + 587 * g + 114 * b + 500) / 1000);
          else image.at<cv::Vec3b>(y, x) = cv::Vec3b(b, g, r);
        }
      }
    } else {
      info.out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
      jpeg_start_decompress(&info);
      image.create(int(info.output_height), int(info.output_width), grey ? CV_8UC1 : CV_8UC3);
      while (info.output_scanline < info.output_height) {
        row = image.ptr<unsigned char>(int(info.output_scanline));
        jpeg_read_scanlines(&info, &row, 1);
      }
    }
    jpeg_finish_decompress(&info);
  }
  jpeg_destroy_decompress(&info);
  if (err.failed) throw core::InputError(where, std::string("damaged JPEG (") + err.message + ")");
  apply_orientation(image, orientation);
  return image;
}

}  // namespace analysis
