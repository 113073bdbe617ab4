#include "analysis/jpeg_colour.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>

#include "analysis/jpeg_decode.hpp"

namespace analysis {
namespace {

// ITU-T T.81 Annex K's tables (natural order), which libjpeg scales by its quality.
constexpr std::array<int, 64> kLuminance = {16, 11, 10, 16, 24,  40,  51,  61,  12, 12, 14, 19, 26,  58,  60,  55,
                                            14, 13, 16, 24, 40,  57,  69,  56,  14, 17, 22, 29, 51,  87,  80,  62,
                                            18, 22, 37, 56, 68,  109, 103, 77,  24, 35, 55, 64, 81,  104, 113, 92,
                                            49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99};
constexpr std::array<int, 64> kChrominance = {17, 18, 24, 47, 99, 99, 99, 99, 18, 21, 26, 66, 99, 99, 99, 99,
                                              24, 26, 56, 99, 99, 99, 99, 99, 47, 66, 99, 99, 99, 99, 99, 99,
                                              99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
                                              99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99};

// libjpeg's quality (1-100) whose scaling of `standard` is nearest `table` (natural order)
int nearest_quality(const std::array<int, 64>& table, const std::array<int, 64>& standard) {
  int best = 0;
  long best_gap = -1;
  for (int q = 1; q <= 100; ++q) {
    const long scale = q < 50 ? 5000 / q : 200 - 2 * q;  // jpeg_quality_scaling
    long gap = 0;
    for (int k = 0; k < 64; ++k) gap += std::labs(std::clamp((standard[k] * scale + 50) / 100, 1L, 255L) - table[k]);
    if (best_gap < 0 || gap <= best_gap) best_gap = gap, best = q;  // (ties: the higher quality)
  }
  return best;
}

}  // namespace

std::string JpegColour::sampling() const {
  if (across == 1 && down == 1) return "4:4:4";
  if (across == 2 && down == 2) return "4:2:0";
  if (across == 2 && down == 1) return "4:2:2";
  if (across == 1 && down == 2) return "4:4:0";
  return std::to_string(across) + " x " + std::to_string(down);
}

std::optional<JpegColour> read_jpeg_colour(const std::filesystem::path& file) {
  const auto header = read_jpeg_header(file);
  if (!header || header->components.size() != 3) return std::nullopt;
  const auto& k = header->components;
  JpegColour c;
  int h_max = 1, v_max = 1;
  for (const auto& e : k) h_max = std::max(h_max, e.h), v_max = std::max(v_max, e.v);
  for (std::size_t e = 1; e < 3; ++e) c.across = std::max(c.across, h_max / k[e].h), c.down = std::max(c.down, v_max / k[e].v);
  const int t = k[1].table;
  if (t >= 0 && t < 4 && header->have_table[std::size_t(t)])
    c.quality = nearest_quality(header->tables[std::size_t(t)], t == k[0].table ? kLuminance : kChrominance);
  return c;
}

std::string see_through_jpeg_warning(const std::string& name, const JpegColour& c, JpegColourUpsampling how) {
  const bool half = c.across * c.down > 1, low = c.quality > 0 && c.quality < 95;
  if (!half && !low) return "";
  std::string what = half ? "its colour at reduced resolution (" + c.sampling() + ")" : "its colour";
  if (c.quality > 0) what += std::string(half ? " and" : "") + " at quality " + std::to_string(c.quality);
  // (bench/transparent_split.sh: TAED at opacity 0.3 and 0.6, quality 92)
  const bool guided = half && how == JpegColourUpsampling::guided;
  return "the photo is a JPEG with " + what + ": " + name + "'s share of each pixel blurs across particle edges" +
         (guided ? " (less with its colour upsampled guided by the brightness, as here)" : "") + ", and its CoV reads high (" +
         (guided ? "4-23 %" : "7-36 %") + " on the test renders, against 0-12 % from PNG, TIFF or JPEG 4:4:4 at quality 95 or more)";
}

}  // namespace analysis
