// JPEG decoding with libjpeg(-turbo) directly, so that a damaged file is an error: OpenCV's
// reader prints libjpeg's warnings ("Premature end of JPEG file") to stderr and returns
// the picture with grey where the data ran out, which would be analysed as particles.
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace analysis {

// How a JPEG's colour, kept at half resolution (4:2:0, 4:2:2), is brought to every pixel:
// libjpeg's triangle weights, or those weighted by the likeness of each pixel's brightness to
// the samples' (guided_colour.hpp). A JPEG with colour at every pixel reads the same either way.
enum class JpegColourUpsampling { libjpeg, guided };

// Decodes a whole JPEG into 8-bit BGR (grey = false) or one channel (grey = true), turned
// upright by its EXIF orientation as OpenCV's reader does. Any libjpeg warning or error throws
// core::InputError(where, libjpeg's message); libjpeg prints nothing. A CMYK or YCCK JPEG is
// read as Adobe writes it (inverted CMYK). With min_width > 0 the picture is decoded at the
// smallest DCT scale (1/2, 1/4, 1/8) whose upright width is still at least min_width px.
// `colour` guided applies to a colour picture at full scale (libjpeg's otherwise).
cv::Mat decode_jpeg(const std::vector<unsigned char>& bytes, bool grey, const std::string& where, int min_width = 0,
                    JpegColourUpsampling colour = JpegColourUpsampling::libjpeg);

// Decodes a plain JPEG (not CMYK, upright: EXIF orientation 1) into `image`, 8-bit BGR, a group
// of rows at a time, so that another thread can use the rows decoded so far: `sized` is
// called once `image` is allocated, then rows_done(n) each time rows [0, n) are whole. Returns
// false, decoding nothing, for any other JPEG (decode_jpeg reads those). Throws as decode_jpeg;
// the rows not yet decoded are then left as they were.
bool decode_jpeg_rows(const std::vector<unsigned char>& bytes, const std::string& where, cv::Mat3b& image,
                      const std::function<void()>& sized, const std::function<void(int)>& rows_done,
                      JpegColourUpsampling colour = JpegColourUpsampling::libjpeg);

// A JPEG's frame as its header gives it: each component's sampling factors and quantisation
// table, and those tables' steps in natural (row by row) order.
struct JpegHeader {
  struct Component {
    int h = 1, v = 1, table = 0;
  };
  std::vector<Component> components;
  std::array<std::array<int, 64>, 4> tables{};
  std::array<bool, 4> have_table{};
};
// Reads the header only, through libjpeg; nullopt for a file that is missing, not a JPEG, or
// whose header libjpeg refuses or warns about.
std::optional<JpegHeader> read_jpeg_header(const std::filesystem::path& file);

}  // namespace analysis
