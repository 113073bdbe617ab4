#include "dem/team.hpp"

#include <sched.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <string>

namespace dem {
namespace {

// Set on the team's threads while they run a call (and on the caller during one), so that
// a call from inside one runs alone instead of waiting for itself.
thread_local bool in_team = false;

// How long a member spins for the next call before it sleeps: several time steps, so that a
// run keeps its members awake from step to step, and short enough that an idle team costs
// nothing measurable.
constexpr auto kSpin = std::chrono::microseconds(300);

}  // namespace

Team::Team() {
  cpu_set_t set;
  cpus_ = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : int(std::thread::hardware_concurrency());
  cpus_ = std::max(cpus_, 1);
  if (const char* policy = std::getenv("OMP_WAIT_POLICY")) {
    std::string p(policy);
    for (char& c : p) c = char(std::tolower(static_cast<unsigned char>(c)));
    passive_ = p == "passive";
  }
}

Team& Team::shared() {
  static Team team;
  return team;
}

void Team::grow(int threads) {
  // (under busy_, between calls)
  while (int(members_.size()) + 1 < threads) {
    // the member waits for the call after the current epoch (read before any bump of it)
    const int index = int(members_.size()) + 1;
    const std::uint32_t seen = epoch_.load(std::memory_order_relaxed);
    members_.emplace_back([this, index, seen] { serve(index, seen); });
  }
}

Team::~Team() {
  stop_ = true;
  epoch_.fetch_add(1, std::memory_order_release);
  epoch_.notify_all();
  for (std::thread& t : members_) t.join();
}

void Team::fail(std::exception_ptr e) {
  const std::lock_guard<std::mutex> lock(error_mutex_);
  if (!error_) error_ = e;
}

void Team::serve(int index, std::uint32_t seen) {
  in_team = true;
  for (;;) {
    // the next call: spin, then sleep
    std::uint32_t now = epoch_.load(std::memory_order_acquire);
    if (now == seen && sleepy_.load(std::memory_order_relaxed)) {
      epoch_.wait(seen, std::memory_order_acquire);
      now = epoch_.load(std::memory_order_acquire);
    }
    if (now == seen) {
      const auto until = std::chrono::steady_clock::now() + kSpin;
      for (int k = 0; (now = epoch_.load(std::memory_order_acquire)) == seen; ++k) {
        __builtin_ia32_pause();
        if ((k & 255) == 255 && std::chrono::steady_clock::now() > until) {
          epoch_.wait(seen, std::memory_order_acquire);
        }
      }
    }
    seen = now;
    if (stop_) return;
    if (index < n_) {
      try {
        fn_(ctx_, index, n_);
      } catch (...) {
        fail(std::current_exception());
      }
    }
    const bool sleepy = sleepy_.load(std::memory_order_relaxed);  // (before the count lets the caller go on)
    if (pending_.fetch_sub(1, std::memory_order_release) == 1 && sleepy) pending_.notify_all();
  }
}

void Team::dispatch(int n, Fn fn, void* ctx) {
  std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
  if (n <= 1 || in_team || !lock.owns_lock()) {
    fn(ctx, 0, 1);
    return;
  }
  grow(n);
  fn_ = fn, ctx_ = ctx, n_ = n;
  sleepy_.store(passive_ || n > cpus_, std::memory_order_relaxed);
  error_ = nullptr;
  pending_.store(int(members_.size()), std::memory_order_relaxed);
  epoch_.fetch_add(1, std::memory_order_release);
  epoch_.notify_all();
  in_team = true;
  try {
    fn(ctx, 0, n);
  } catch (...) {
    fail(std::current_exception());
  }
  in_team = false;
  if (sleepy_.load(std::memory_order_relaxed)) {
    for (int p; (p = pending_.load(std::memory_order_acquire)) > 0;) pending_.wait(p, std::memory_order_acquire);
  } else {
    while (pending_.load(std::memory_order_acquire) > 0) __builtin_ia32_pause();
  }
  if (error_) std::rethrow_exception(error_);
}

}  // namespace dem
