// A CSR list (start: n + 1 offsets; items) built by a team in blocks of rows: each block's
// rows are found into a buffer of the block's own by whichever thread runs it, then copied
// into place in row order, so the list is the same for any thread count and each row is
// searched once (a count pass and a fill pass would search it twice).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "dem/team.hpp"

namespace dem {

struct RowBlocks {
  static constexpr std::int64_t kRows = 256;
  std::vector<std::vector<std::int32_t>> found;  // per block, its rows' items in row order
};

// find(i, push) pushes row i's items; start gets the offsets.
template <class Find>
void find_rows(int threads, std::int64_t n, RowBlocks& rb, std::vector<std::int32_t>& start, Find&& find) {
  const std::int64_t blocks = (n + RowBlocks::kRows - 1) / RowBlocks::kRows;
  if (rb.found.size() < std::size_t(blocks)) rb.found.resize(std::size_t(blocks));
  start.assign(std::size_t(n) + 1, 0);
  Team::shared().parallel_for(threads, blocks, 1, [&](std::int64_t blk) {
    std::vector<std::int32_t>& found = rb.found[std::size_t(blk)];
    found.clear();
    auto push = [&](std::int32_t item) { found.push_back(item); };
    for (std::int64_t i = blk * RowBlocks::kRows, e = std::min(n, i + RowBlocks::kRows); i < e; ++i) {
      const std::size_t before = found.size();
      find(i, push);
      start[std::size_t(i) + 1] = std::int32_t(found.size() - before);
    }
  });
  for (std::int64_t i = 0; i < n; ++i) start[std::size_t(i) + 1] += start[std::size_t(i)];
}

// Copies the rows found into items (sized start[n] by the caller), then settle(i) on each
// row in place (in the same block, while it is in the cache).
template <class Settle>
void place_rows(int threads, std::int64_t n, const RowBlocks& rb, const std::vector<std::int32_t>& start,
                std::vector<std::int32_t>& items, Settle&& settle) {
  const std::int64_t blocks = (n + RowBlocks::kRows - 1) / RowBlocks::kRows;
  Team::shared().parallel_for(threads, blocks, 1, [&](std::int64_t blk) {
    const std::vector<std::int32_t>& found = rb.found[std::size_t(blk)];
    const std::int64_t first = blk * RowBlocks::kRows;
    std::copy(found.begin(), found.end(), items.begin() + start[std::size_t(first)]);
    for (std::int64_t i = first, e = std::min(n, first + RowBlocks::kRows); i < e; ++i) settle(i);
  });
}

}  // namespace dem
