// The pool under core/parallel.h: every index once, nested loops inline, exceptions reach the
// caller, the same bits for any thread count, and a loop that does not wait for a stalled worker.
#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"

namespace lumiflow {
namespace {

const std::ptrdiff_t kSizes[] = {0, 1, 2, kLoopChunks - 1, kLoopChunks, kLoopChunks + 1, 1000, 4095, 4096, 4097, 100003};

// Also on no more threads than asked for, after a loop that used more.
TEST(ThreadPool, EveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8, 2})
    for (std::ptrdiff_t n : kSizes) {
      ThreadScope scope(threads);
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n)), dynamic_hits(static_cast<std::size_t>(n));
      std::atomic<int> beyond{0};
      parallel_for(n, [&](std::ptrdiff_t i) {
        hits[static_cast<std::size_t>(i)]++;
        if (thread_index() >= threads) beyond++;
      });
      EXPECT_EQ(beyond.load(), 0) << threads << " threads, n = " << n;
      parallel_for_dynamic(n, [&](std::ptrdiff_t i) { dynamic_hits[static_cast<std::size_t>(i)]++; });
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        ASSERT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << threads << " threads, n = " << n << ", i = " << i;
        ASSERT_EQ(dynamic_hits[static_cast<std::size_t>(i)].load(), 1) << threads << " threads, n = " << n << ", i = " << i;
      }
      // The maximum sits at a different index for each n.
      const double m = parallel_max<double>(n, [&](std::ptrdiff_t i) { return i == n / 3 ? 1e9 : double(i % 7); }, -1.0);
      EXPECT_EQ(m, n == 0 ? -1.0 : 1e9) << threads << " threads, n = " << n;
    }
}

TEST(ThreadPool, NestedLoopsRunInlineOnTheOuterThread) {
  ThreadScope scope(3);
  const std::ptrdiff_t outer = 16, inner = 1000;
  std::vector<std::atomic<int>> hits(static_cast<std::size_t>(outer * inner));
  std::atomic<int> moved{0};
  parallel_for(outer, [&](std::ptrdiff_t o) {
    EXPECT_TRUE(inside_parallel_region());
    EXPECT_TRUE(single_threaded());
    const auto self = std::this_thread::get_id();
    parallel_for(inner, [&](std::ptrdiff_t i) {
      if (std::this_thread::get_id() != self) moved++;
      hits[static_cast<std::size_t>(o * inner + i)]++;
    });
    const double s = deterministic_sum<double>(inner * 5, [](std::ptrdiff_t i) { return double(i); });
    EXPECT_EQ(s, double(inner * 5) * double(inner * 5 - 1) / 2);
  });
  EXPECT_FALSE(inside_parallel_region());
  EXPECT_EQ(moved.load(), 0);
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

TEST(ThreadPool, ExceptionReachesTheCallerAndThePoolStaysUsable) {
  for (int threads : {1, 2, 3}) {
    ThreadScope scope(threads);
    for (std::ptrdiff_t thrower : {std::ptrdiff_t{0}, std::ptrdiff_t{555}, std::ptrdiff_t{999}}) {
      try {
        parallel_for(1000, [&](std::ptrdiff_t i) {
          if (i == thrower) throw std::runtime_error("index " + std::to_string(i));
        });
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "index " + std::to_string(thrower));
      }
      EXPECT_FALSE(inside_parallel_region());
      std::vector<std::atomic<int>> hits(1000);
      parallel_for(1000, [&](std::ptrdiff_t i) { hits[static_cast<std::size_t>(i)]++; });
      for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
    }
    EXPECT_THROW(deterministic_sum<double>(100000, [](std::ptrdiff_t i) -> double {
                   if (i == 50000) throw std::out_of_range("sum");
                   return 1.0;
                 }),
                 std::out_of_range);
    // A team member that throws releases the others at their barrier.
    EXPECT_THROW(ThreadPool::instance().run_team(
                     threads,
                     [](void*, int t, int nt) {
                       if (t == nt - 1) throw std::logic_error("member");
                       ThreadPool::team_barrier();
                       ThreadPool::team_barrier();
                     },
                     nullptr),
                 std::logic_error);
    EXPECT_EQ(deterministic_sum<double>(100000, [](std::ptrdiff_t) { return 1.0; }), 100000.0);
  }
}

double mixed_sum(int threads, std::ptrdiff_t n) {
  ThreadScope scope(threads);
  // Terms of very different magnitude: any change of association order changes the bits.
  return deterministic_sum<double>(n, [](std::ptrdiff_t i) {
    Rng r(5, {static_cast<std::uint64_t>(i)});
    return std::ldexp(r.uniform(), static_cast<int>(i % 61) - 30);
  });
}

TEST(ThreadPool, DeterministicSumHasTheSameBitsForOneTwoThreeAndEightThreads) {
  for (std::ptrdiff_t n : {1, 4097, 3 * 4096 + 5, 1000003}) {
    const double one = mixed_sum(1, n);
    for (int threads : {2, 3, 8}) {
      const double other = mixed_sum(threads, n);
      EXPECT_EQ(std::memcmp(&one, &other, sizeof one), 0) << threads << " threads, n = " << n;
    }
  }
}

// Members 0..nt-1 once each; nobody passes a barrier before every member has reached it.
struct TeamRecord {
  std::vector<std::atomic<int>> members;
  std::atomic<int> arrived{0}, size{0}, early{0};
  explicit TeamRecord(int threads) : members(static_cast<std::size_t>(threads)) {}
};

TEST(ThreadPool, TeamMembersMeetAtTheirBarriers) {
  for (int threads : {2, 3, 8}) {
    ThreadScope scope(threads);
    TeamRecord record(threads);
    ThreadPool::instance().run_team(
        threads,
        [](void* c, int t, int nt) {
          TeamRecord& r = *static_cast<TeamRecord*>(c);
          r.members[static_cast<std::size_t>(t)]++;
          r.size = nt;
          if (t == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
          r.arrived++;
          ThreadPool::team_barrier();
          if (r.arrived.load() != nt) r.early++;
          ThreadPool::team_barrier();
        },
        &record);
    const int nt = record.size.load();
    EXPECT_GE(nt, 1);
    EXPECT_LE(nt, threads);
    std::printf("%d threads: a team of %d\n", threads, nt);
    EXPECT_EQ(record.arrived.load(), nt);
    EXPECT_EQ(record.early.load(), 0);
    for (int t = 0; t < threads; ++t) EXPECT_EQ(record.members[static_cast<std::size_t>(t)].load(), t < nt ? 1 : 0) << t;
  }
}

// A worker whose core is taken (the test hook keeps it from joining): the caller runs every
// chunk itself and returns. A watchdog releases the worker after 20 s, in which case the loop
// had waited for it.
TEST(ThreadPool, LoopCompletesWhileAWorkerIsStalled) {
  ThreadScope scope(2);
  parallel_for(100, [](std::ptrdiff_t) {});  // the worker exists and waits for work
  ThreadPool::stall_workers_for_testing(true);
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::atomic<bool> fired{false};
  std::thread watchdog([&] {
    std::unique_lock lock(m);
    if (!cv.wait_for(lock, std::chrono::seconds(20), [&] { return done; })) {
      fired = true;
      ThreadPool::stall_workers_for_testing(false);
    }
  });
  for (int round = 0; round < 50; ++round) {
    std::vector<int> by(1000, -1);
    parallel_for(1000, [&](std::ptrdiff_t i) { by[static_cast<std::size_t>(i)] = thread_index(); });
    for (int b : by) ASSERT_EQ(b, 0) << "round " << round;
    int members = 0;
    ThreadPool::instance().run_team(2, [](void* c, int, int nt) { *static_cast<int*>(c) = nt; }, &members);
    ASSERT_EQ(members, 1);
  }
  {
    std::lock_guard lock(m);
    done = true;
  }
  cv.notify_all();
  watchdog.join();
  ThreadPool::stall_workers_for_testing(false);
  EXPECT_FALSE(fired.load()) << "the loop waited for the stalled worker";
  std::vector<std::atomic<int>> hits(100000);
  parallel_for(100000, [&](std::ptrdiff_t i) { hits[static_cast<std::size_t>(i)]++; });
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

// Passive waiting changes how threads wait, not what they compute; its teams are one thread.
TEST(ThreadPool, PassiveWaitingGivesTheSameResults) {
  const double spinning = mixed_sum(2, 1000003);
  ThreadPool::set_passive(true);
  const double passive = mixed_sum(2, 1000003);
  ThreadScope scope(2);
  std::vector<std::atomic<int>> hits(100003);
  for (int round = 0; round < 20; ++round) parallel_for(100003, [&](std::ptrdiff_t i) { hits[static_cast<std::size_t>(i)]++; });
  int members = 0;
  ThreadPool::instance().run_team(2, [](void* c, int, int nt) { *static_cast<int*>(c) = nt; }, &members);
  ThreadPool::set_passive(false);
  EXPECT_EQ(std::memcmp(&spinning, &passive, sizeof passive), 0);
  for (const auto& h : hits) ASSERT_EQ(h.load(), 20);
  EXPECT_EQ(members, 1);
}

// A job of more threads than the free cores waits as a passive one does: the same results, and
// its teams are one thread (a team of two forms on an idle machine otherwise).
TEST(ThreadPool, JobsThatOutnumberTheFreeCoresWaitPassively) {
  const double spinning = mixed_sum(2, 1000003);
  ThreadPool::set_free_cores(1);
  const double crowded = mixed_sum(2, 1000003);
  int members = 0;
  for (int round = 0; round < 20; ++round)
    ThreadPool::instance().run_team(2, [](void* c, int, int nt) { *static_cast<int*>(c) = std::max(*static_cast<int*>(c), nt); },
                                    &members);
  ThreadPool::set_free_cores(0);
  const double unknown = mixed_sum(2, 1000003);
  EXPECT_EQ(members, 1);
  EXPECT_EQ(std::memcmp(&spinning, &crowded, sizeof crowded), 0);
  EXPECT_EQ(std::memcmp(&spinning, &unknown, sizeof unknown), 0);
}

}  // namespace
}  // namespace lumiflow
