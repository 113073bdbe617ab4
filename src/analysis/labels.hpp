// The label image every analysis step shares: one byte per pixel, 0..n-1 = species index.
#pragma once
#include <cstdint>

namespace analysis {

constexpr std::uint8_t kMaxSpecies = 16;
constexpr std::uint8_t kOutsideRoi = 253;    // not analysed (outside the region of interest)
constexpr std::uint8_t kBackground = 254;    // matched the background reference colour
constexpr std::uint8_t kUnclassified = 255;  // no reference within the rejection distance

inline bool is_species(std::uint8_t label) { return label < kMaxSpecies; }

}  // namespace analysis
