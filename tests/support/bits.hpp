// Exact comparison of doubles for tests that hold a batched (SIMD) kernel against its scalar
// code: the same bits, not the same value within a tolerance (so -0.0 and 0.0 differ).
#pragma once
#include <cstring>

namespace test_bits {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace test_bits
