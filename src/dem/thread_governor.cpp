#include "dem/thread_governor.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace dem {

ThreadGovernor::ThreadGovernor(int ceiling, bool adapt)
    : ceiling_(std::max(1, ceiling)), current_(std::max(1, ceiling)), adapt_(adapt && ceiling > 1) {}

void ThreadGovernor::start_window(double now) {
  window_start_ = now;
  window_work_ = 0;
}

int ThreadGovernor::update(double work, double now) {
  if (!adapt_) return current_;
  if (!started_) {
    started_ = true;
    start_window(now);
    next_probe_ = now + kWindow;  // the first probe right after the first window
    return current_;
  }
  window_work_ += work;
  const double elapsed = now - window_start_;
  if (elapsed < kWindow) return current_;
  const double rate = window_work_ / elapsed;
  if (probing_) {
    probing_ = false;
    if (rate > kMargin * base_rate_) {
      probe_wait_ = kFirstProbe;  // kept: look again soon, maybe further the same way
    } else {
      current_ = before_probe_;
      ++changes_;
      probe_wait_ = std::min(std::max(2 * probe_wait_, kLostProbe), kLastProbe);
    }
    next_probe_ = now + probe_wait_;
  } else if (now >= next_probe_) {
    // in turn: one thread fewer, one more, half as many (past a plateau: every count above
    // the free cores is as slow as the next), skipping those out of range or the same
    base_rate_ = rate;
    before_probe_ = current_;
    for (int tries = 0; tries < 3 && current_ == before_probe_; ++tries) {
      const int kind = probe_kind_++ % 3;
      const int to = kind == 0 ? current_ - 1 : kind == 1 ? current_ + 1 : current_ / 2;
      if (to >= 1 && to <= ceiling_) current_ = to;
    }
    if (current_ != before_probe_) ++changes_, probing_ = true;
  }
  start_window(now);
  return current_;
}

bool adapt_threads_from_environment() {
  const char* v = std::getenv("SEGHEAP_ADAPT_THREADS");
  return !(v && std::string(v) == "0");
}

}  // namespace dem
