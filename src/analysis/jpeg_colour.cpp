#include "analysis/jpeg_colour.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <vector>

namespace analysis {
namespace {

// The tables' entries as a file stores them (zigzag order) from their natural (row by row) order.
constexpr std::array<int, 64> kNaturalOfZigzag = {0,  1,  8,  16, 9,  2,  3,  10, 17, 24, 32, 25, 18, 11, 4,  5,
                                                  12, 19, 26, 33, 40, 48, 41, 34, 27, 20, 13, 6,  7,  14, 21, 28,
                                                  35, 42, 49, 56, 57, 50, 43, 36, 29, 22, 15, 23, 30, 37, 44, 51,
                                                  58, 59, 52, 45, 38, 31, 39, 46, 53, 60, 61, 54, 47, 55, 62, 63};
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
  std::ifstream in(file, std::ios::binary);
  auto byte = [&]() -> int { return in.get(); };  // -1 at the end
  if (byte() != 0xFF || byte() != 0xD8) return std::nullopt;
  std::array<std::array<int, 64>, 4> tables{};
  std::array<bool, 4> have{};
  struct Component {
    int h = 1, v = 1, table = 0;
  };
  std::vector<Component> components;
  for (;;) {
    int m = byte();
    if (m != 0xFF) return std::nullopt;
    while (m == 0xFF) m = byte();  // fill bytes
    if (m < 0) return std::nullopt;
    if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7) || m == 0x01) continue;  // no length
    if (m == 0xD9) return std::nullopt;
    const int hi = byte(), lo = byte();
    if (hi < 0 || lo < 0) return std::nullopt;
    const int length = hi << 8 | lo;
    if (length < 2) return std::nullopt;
    std::vector<unsigned char> seg(std::size_t(length - 2));
    if (!in.read(reinterpret_cast<char*>(seg.data()), std::streamsize(seg.size()))) return std::nullopt;
    if (m == 0xDB) {  // quantisation tables
      std::size_t p = 0;
      while (p < seg.size()) {
        const int precision = seg[p] >> 4, id = seg[p] & 3;
        ++p;
        const std::size_t size = precision ? 128 : 64;
        if (p + size > seg.size()) return std::nullopt;
        for (int k = 0; k < 64; ++k)
          tables[std::size_t(id)][std::size_t(kNaturalOfZigzag[std::size_t(k)])] =
              precision ? seg[p + 2 * std::size_t(k)] << 8 | seg[p + 2 * std::size_t(k) + 1] : seg[p + std::size_t(k)];
        have[std::size_t(id)] = true;
        p += size;
      }
    } else if ((m >= 0xC0 && m <= 0xCF) && m != 0xC4 && m != 0xC8 && m != 0xCC) {  // a frame
      if (seg.size() < 6) return std::nullopt;
      const int n = seg[5];
      if (seg.size() < 6 + 3 * std::size_t(n)) return std::nullopt;
      for (int c = 0; c < n; ++c) {
        const unsigned char* d = &seg[6 + 3 * std::size_t(c)];
        components.push_back({std::max(1, d[1] >> 4), std::max(1, d[1] & 15), d[2] & 3});
      }
    } else if (m == 0xDA) {  // the scan: every table the frame needs comes before it
      break;
    }
  }
  if (components.size() != 3) return std::nullopt;
  JpegColour c;
  int h_max = 1, v_max = 1;
  for (const auto& k : components) h_max = std::max(h_max, k.h), v_max = std::max(v_max, k.v);
  for (std::size_t k = 1; k < 3; ++k)
    c.across = std::max(c.across, h_max / components[k].h), c.down = std::max(c.down, v_max / components[k].v);
  const int t = components[1].table;
  if (have[std::size_t(t)])
    c.quality = nearest_quality(tables[std::size_t(t)], t == components[0].table ? kLuminance : kChrominance);
  return c;
}

std::string see_through_jpeg_warning(const std::string& name, const JpegColour& c) {
  const bool half = c.across * c.down > 1, low = c.quality > 0 && c.quality < 95;
  if (!half && !low) return "";
  std::string what = half ? "its colour at reduced resolution (" + c.sampling() + ")" : "its colour";
  if (c.quality > 0) what += std::string(half ? " and" : "") + " at quality " + std::to_string(c.quality);
  return "the photo is a JPEG with " + what + ": " + name +
         "'s share of each pixel blurs across particle edges, and its CoV reads high (10-36 % on the test renders, against 5-12 % "
         "from PNG, TIFF or JPEG 4:4:4 at quality 95 or more)";
}

}  // namespace analysis
