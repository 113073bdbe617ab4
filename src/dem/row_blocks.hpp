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
  // per block, its rows' items in row order: the first used[blk] of found[blk] (the rest is
  // room, kept from build to build)
  std::vector<std::vector<std::int32_t>> found;
  std::vector<std::size_t> used;
};

// Where a row's items go: one at a time, a candidate kept or not, or a run of candidates
// [lo, hi) each kept where keeps(j) holds. Candidates are written without a branch on the
// test (each one stored, the end moved on by the test): in a search the test falls either
// way at random, and as a branch it was mispredicted about as often as it was taken.
class RowSink {
 public:
  RowSink(std::vector<std::int32_t>& buffer, std::size_t& used) : buffer_(buffer), used_(used) {}
  void operator()(std::int32_t item) {
    room(1);
    buffer_[used_++] = item;
  }
  // item, kept if `kept` (stored either way, the end moved on by the test)
  void keep(std::int32_t item, bool kept) {
    room(1);
    buffer_[used_] = item;
    used_ += kept ? 1 : 0;
  }
  template <class Keeps>
  void run(std::int32_t lo, std::int32_t hi, Keeps&& keeps) {
    if (hi <= lo) return;
    room(std::size_t(hi - lo));
    std::int32_t* const first = buffer_.data() + used_;
    std::int32_t* out = first;
    for (std::int32_t j = lo; j < hi; ++j) {
      *out = j;
      out += keeps(j) ? 1 : 0;
    }
    used_ += std::size_t(out - first);
  }

 private:
  void room(std::size_t more) {
    if (used_ + more > buffer_.size()) buffer_.resize(std::max(2 * buffer_.size(), used_ + more + 256));
  }
  std::vector<std::int32_t>& buffer_;
  std::size_t& used_;
};

// find(i, sink) puts row i's items in the sink (a RowSink); start gets the offsets.
template <class Find>
void find_rows(int threads, std::int64_t n, RowBlocks& rb, std::vector<std::int32_t>& start, Find&& find) {
  const std::int64_t blocks = (n + RowBlocks::kRows - 1) / RowBlocks::kRows;
  if (rb.found.size() < std::size_t(blocks)) rb.found.resize(std::size_t(blocks));
  rb.used.assign(rb.found.size(), 0);
  start.assign(std::size_t(n) + 1, 0);
  Team::shared().parallel_for(threads, blocks, 1, [&](std::int64_t blk) {
    std::size_t& used = rb.used[std::size_t(blk)];
    RowSink sink(rb.found[std::size_t(blk)], used);
    for (std::int64_t i = blk * RowBlocks::kRows, e = std::min(n, i + RowBlocks::kRows); i < e; ++i) {
      const std::size_t before = used;
      find(i, sink);
      start[std::size_t(i) + 1] = std::int32_t(used - before);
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
    std::copy(found.begin(), found.begin() + std::ptrdiff_t(rb.used[std::size_t(blk)]), items.begin() + start[std::size_t(first)]);
    for (std::int64_t i = first, e = std::min(n, first + RowBlocks::kRows); i < e; ++i) settle(i);
  });
}

}  // namespace dem
