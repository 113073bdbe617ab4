// The step's thread team (team.hpp): every member runs at once on its own thread, every
// index of a parallel loop runs exactly once, an exception reaches the caller, a call from
// inside a call runs alone, and the team is reused from call to call.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dem/team.hpp"

namespace {

TEST(Team, RunsEveryMemberAtOnceOnItsOwnThread) {
  dem::Team& team = dem::Team::shared();
  for (int round = 0; round < 50; ++round) {
    constexpr int n = 3;
    std::vector<std::thread::id> who(n);
    std::vector<int> size(n, 0);
    std::atomic<int> arrived{0};
    team.run(n, [&](int t, int m) {
      who[t] = std::this_thread::get_id();
      size[t] = m;
      // a barrier: it ends only if all n run at the same time
      arrived.fetch_add(1);
      while (arrived.load() < n) std::this_thread::yield();
    });
    EXPECT_EQ(who[0], std::this_thread::get_id());
    EXPECT_EQ(std::set<std::thread::id>(who.begin(), who.end()).size(), std::size_t(n));
    for (int m : size) EXPECT_EQ(m, n);
  }
}

TEST(Team, MoreThreadsThanCpusStillRunAtOnce) {
  // the members then sleep between calls instead of spinning; all still run concurrently
  const int n = int(std::max(1u, std::thread::hardware_concurrency())) + 2;
  for (int round = 0; round < 20; ++round) {
    std::atomic<int> arrived{0}, calls{0};
    dem::Team::shared().run(n, [&](int, int m) {
      EXPECT_EQ(m, n);
      calls.fetch_add(1);
      arrived.fetch_add(1);
      while (arrived.load() < n) std::this_thread::yield();
    });
    EXPECT_EQ(calls.load(), n);
  }
}

TEST(Team, ParallelForVisitsEachIndexOnce) {
  std::vector<std::atomic<int>> hits(10007);
  dem::Team::shared().parallel_for(2, std::int64_t(hits.size()), 256, [&](std::int64_t i) { hits[i].fetch_add(1); });
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

TEST(Team, ExceptionReachesTheCaller) {
  auto call = [](int thrower) {
    dem::Team::shared().run(2, [&](int t, int) {
      if (t == thrower) throw std::runtime_error("member " + std::to_string(t));
    });
  };
  EXPECT_THROW(call(0), std::runtime_error);
  EXPECT_THROW(call(1), std::runtime_error);
  // and the team still works afterwards
  std::atomic<int> calls{0};
  dem::Team::shared().run(2, [&](int, int) { calls.fetch_add(1); });
  EXPECT_EQ(calls.load(), 2);
}

TEST(Team, NestedCallRunsAlone) {
  std::atomic<int> inner_calls{0}, inner_size{0};
  dem::Team::shared().run(2, [&](int, int) {
    dem::Team::shared().run(2, [&](int t, int m) {
      EXPECT_EQ(t, 0);
      inner_size.store(m);
      inner_calls.fetch_add(1);
    });
  });
  EXPECT_EQ(inner_calls.load(), 2);  // once per outer member
  EXPECT_EQ(inner_size.load(), 1);
}

}  // namespace
