// A fixed team of threads for the step's parallel loops, kept between calls. A time step of
// the bench pour is two parallel phases of ~50 µs per thread; an OpenMP parallel region cost
// 2-3 µs to start and 1-2 µs to end on these machines (per-step timings, 2 threads), the
// team's hand-off (one counter bumped, one counted down) a fraction of that. Between calls
// the members spin for a while, then sleep (std::atomic::wait) until the next call. With
// OMP_WAIT_POLICY=passive (as for OpenMP: a machine whose cores are busy with other work),
// and for a call with more threads than the process has CPUs, nobody spins: members sleep
// at once and the caller sleeps until the last one is done (spinning there kept the thread
// it waited for off its CPU: 3 threads on 2 cores ran 5x slower than OpenMP).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace dem {

class Team {
 public:
  // The process's team; it grows to the largest n asked for (and never shrinks).
  static Team& shared();

  // Runs f(t, n) on n threads at once, t = 0 on the calling thread, as an OpenMP parallel
  // region would (f shares out the work by t and n); returns when every call has returned,
  // rethrowing the first exception one threw. Called from inside a team call, or from a
  // second thread while another's call runs, it runs f(0, 1) alone, as a nested OpenMP
  // region does. (A member that throws where another waits on its progress, as the forces'
  // boundary wait does, leaves that one waiting: the step's phases throw nothing.)
  template <class F>
  void run(int n, F&& f) {
    dispatch(n, [](void* c, int t, int m) { (*static_cast<std::remove_reference_t<F>*>(c))(t, m); }, &f);
  }

  // f(i) for i in [0, count) on n threads, chunks of `chunk` handed out in turn (as OpenMP's
  // schedule(dynamic, chunk)).
  template <class F>
  void parallel_for(int n, std::int64_t count, std::int64_t chunk, F&& f) {
    std::atomic<std::int64_t> next{0};
    run(n, [&](int, int) {
      for (std::int64_t b; (b = next.fetch_add(chunk, std::memory_order_relaxed)) < count;)
        for (std::int64_t i = b, e = std::min(count, b + chunk); i < e; ++i) f(i);
    });
  }

  Team();
  ~Team();

  // For a thread's own spin-wait on another member (k counts its tries): a pause, and after
  // ~4,000 of them (tens of µs) a yield, so that a member waited for that shares the CPU runs.
  static void relax(int& k) {
    if (++k < 4096)
      __builtin_ia32_pause();
    else
      std::this_thread::yield();
  }

 private:
  using Fn = void (*)(void*, int, int);
  void dispatch(int n, Fn fn, void* ctx);
  void grow(int threads);
  void serve(int index, std::uint32_t seen);
  void fail(std::exception_ptr e);

  std::vector<std::thread> members_;  // threads 1 .. size - 1
  alignas(64) std::atomic<std::uint32_t> epoch_{0};  // bumped for each call
  alignas(64) std::atomic<int> pending_{0};          // members yet to finish this call
  Fn fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 1;
  bool stop_ = false;
  bool passive_ = false;  // OMP_WAIT_POLICY=passive
  int cpus_ = 1;          // CPUs this process may run on
  // this call's members and caller sleep instead of spinning (atomic: a member reads it for
  // its wait after a call while the caller may be setting it for the next)
  std::atomic<bool> sleepy_{false};
  std::mutex busy_;  // held by the thread whose call runs
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace dem
