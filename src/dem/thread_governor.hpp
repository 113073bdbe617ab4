// The run's thread count, chosen while it runs from the speed the machine gives it. A team
// of 2 threads on 2 cores that another program also uses waits at every phase of every step
// for a thread that is off its core: two such runs side by side took 9x as long as one alone,
// where two 1-thread runs lose almost nothing. Results are the same for any thread count (to
// the bit), so the count may change between any two steps: the governor measures the work
// rate (sphere-steps per wall second) over windows of a tenth of a second, now and then tries one thread more
// or fewer for a window, and keeps whichever was faster. A probe that loses is tried again
// later and later (up to once a minute), so a steady machine pays almost nothing for it.
// The probes go one thread down, one up and to half as many, in turn.
#pragma once

namespace dem {

class ThreadGovernor {
 public:
  static constexpr double kWindow = 0.1;      // s of wall per measurement (~1,000 steps)
  static constexpr double kFirstProbe = 1.0;  // s to the next probe after one that won
  static constexpr double kLostProbe = 4.0;   // s to the next probe after the first that lost
  static constexpr double kLastProbe = 64.0;  // the longest wait between probes
  static constexpr double kMargin = 1.05;     // a probe must be this much faster to be kept

  // Counts from 1 to `ceiling`, starting at the ceiling; adapt = false keeps it there.
  ThreadGovernor(int ceiling, bool adapt);
  int threads() const { return current_; }
  // `work` sphere-steps done since the last call, at wall time `now` (s, any origin);
  // returns the count for the steps that follow.
  int update(double work, double now);
  int changes() const { return changes_; }

 private:
  void start_window(double now);
  int ceiling_, current_;
  bool adapt_;
  bool started_ = false, probing_ = false;
  int before_probe_ = 0;     // the count a probe left, to return to
  unsigned probe_kind_ = 0;  // which probe is next: fewer, more, half
  double window_start_ = 0, window_work_ = 0;
  double base_rate_ = 0;     // the rate of the window before the probe
  double next_probe_ = 0, probe_wait_ = kFirstProbe;
  int changes_ = 0;
};

// The ceiling the environment allows: SEGHEAP_ADAPT_THREADS=0 turns adapting off.
bool adapt_threads_from_environment();

}  // namespace dem
