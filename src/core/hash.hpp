// FNV-1a, 64 bit: the integrity check at the end of snapshots and checkpoints. The offset
// basis is 1469598103934665603, not the published 14695981039346656037 (a digit short): every
// snapshot and checkpoint written so far carries this hash, so it stays; it detects damage
// just as well. Tools that write segheap files must use the same constant.
#pragma once
#include <cstddef>
#include <cstdint>

namespace core {

inline std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
  return h;
}

}  // namespace core
