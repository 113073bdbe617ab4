// The integrity checks at the end of snapshots and checkpoints.
//
// FNV-1a, 64 bit, a byte at a time: snapshots before format 3 and checkpoints before format 3.
// Its offset basis is 1469598103934665603, not the published 14695981039346656037 (a digit
// short): files written with it carry this hash, so it stays; it detects damage just as well.
//
// From format 3, fnv1a_lanes: the same step on 8-byte little-endian words in four interleaved
// lanes (word k of each 32 bytes into lane k), then the lanes' states and the tail of fewer
// than 32 bytes through fnv1a. A byte-at-a-time FNV is one multiply chain, ~1.1 ns a byte here
// (14.5 ms for a 12.7 MB snapshot of 110,000 clumps, 0.37 s for a 321 MB checkpoint); four
// chains of words take 1.4 ms for that snapshot and 40-70 ms for that checkpoint. Each step is a bijection
// of the lane's state for a given word, so a change to any word is never undone by the
// words after it. Tools that write segheap files must compute the same.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace core {

inline std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
  return h;
}

inline std::uint64_t fnv1a_lanes(const char* data, std::size_t n) {
  constexpr std::uint64_t basis = 1469598103934665603ull, prime = 1099511628211ull;
  std::uint64_t h[4] = {basis, basis ^ 1, basis ^ 2, basis ^ 3};
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int k = 0; k < 4; ++k) {
      std::uint64_t w;
      std::memcpy(&w, data + i + 8 * k, 8);  // little-endian hosts only, as the formats
      h[k] = (h[k] ^ w) * prime;
    }
  return fnv1a(data + i, n - i, fnv1a(reinterpret_cast<const char*>(h), sizeof h));
}

// The checksum a snapshot or checkpoint of format `version` ends in.
inline std::uint64_t file_checksum(std::uint32_t version, const char* data, std::size_t n) {
  return version >= 3 ? fnv1a_lanes(data, n) : fnv1a(data, n);
}

}  // namespace core
