// The thread governor on a simulated machine: a rate of work per thread count that the test
// sets, steps of 1 ms, and the count it chooses.
#include <gtest/gtest.h>

#include <functional>

#include "dem/thread_governor.hpp"

namespace {
struct Machine {
  std::function<double(int threads, double now)> rate;  // sphere-steps per second
  double now = 0, thread_seconds = 0, work = 0;
  // runs the governor for `seconds` of wall in steps of 1 ms; returns the mean count
  double run(dem::ThreadGovernor& g, double seconds) {
    const double end = now + seconds, start = now;
    double used = 0;
    while (now < end) {
      const int t = g.threads();
      const double w = rate(t, now) * 1e-3;
      now += 1e-3;
      used += t * 1e-3;
      work += w;
      g.update(w, now);
    }
    return used / (now - start);
  }
};
}  // namespace

TEST(ThreadGovernor, KeepsEveryThreadOnAnIdleMachineAndProbesLessAndLess) {
  Machine m{[](int t, double) { return t == 2 ? 1.8e7 : 1e7; }};
  dem::ThreadGovernor g(2, true);
  const double mean = m.run(g, 300);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_GT(mean, 1.98);  // the probes at one thread cost under 1 % of the time
  EXPECT_LT(g.changes(), 2 * 12);  // waits doubling to 64 s: about ten probes in 300 s
}

TEST(ThreadGovernor, DropsToOneThreadWithinHalfASecondWhenTheCoresAreBusy) {
  // two threads on cores another run uses: 9x slower than one
  Machine m{[](int t, double) { return t == 2 ? 1e6 : 9e6; }};
  dem::ThreadGovernor g(2, true);
  m.run(g, 0.6);
  EXPECT_EQ(g.threads(), 1);
  const double mean = m.run(g, 300);
  EXPECT_LT(mean, 1.01);
  EXPECT_EQ(g.threads(), 1);
}

TEST(ThreadGovernor, TakesTheCoresBackWhenTheyAreFreeAgain) {
  Machine m{[](int t, double now) { return now < 60 ? (t == 2 ? 1e6 : 9e6) : (t == 2 ? 1.8e7 : 1e7); }};
  dem::ThreadGovernor g(2, true);
  m.run(g, 60);
  EXPECT_EQ(g.threads(), 1);
  m.run(g, 70);  // the longest wait between probes is 64 s
  EXPECT_EQ(g.threads(), 2);
}

TEST(ThreadGovernor, FindsTheFastestCountPastAPlateauOfEquallySlowOnes) {
  // four cores, two of them taken: three or four threads wait on a busy core
  Machine m{[](int t, double) { return t == 1 ? 5e6 : t == 2 ? 9e6 : 2e6; }};
  dem::ThreadGovernor g(4, true);
  m.run(g, 10);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_GT(m.run(g, 200), 1.95);
}

TEST(ThreadGovernor, FixedWhenAdaptingIsOffOrThereIsOneThread) {
  Machine m{[](int t, double) { return t == 2 ? 1e6 : 9e6; }};
  dem::ThreadGovernor off(2, false), one(1, true);
  m.run(off, 5);
  m.run(one, 5);
  EXPECT_EQ(off.threads(), 2);
  EXPECT_EQ(one.threads(), 1);
  EXPECT_EQ(off.changes() + one.changes(), 0);
}
