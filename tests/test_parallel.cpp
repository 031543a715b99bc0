// SPDX-License-Identifier: GPL-3.0-or-later
// The thread pool (include/dcurves/core/parallel.h): coverage of the
// chunks, thread-count-independent reductions, barriers, nesting,
// exceptions, the thread-count setting.
#include <dcurves/core/parallel.h>

#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace dcurves {
namespace {

TEST(Parallel, EveryIndexVisitedOnce) {
  for (int threads : {1, 2, 3, 8}) {
    for (std::size_t n : {std::size_t(1), std::size_t(7), std::size_t(1000), std::size_t(100003)}) {
      for (std::size_t grain : {std::size_t(1), std::size_t(3), std::size_t(64), std::size_t(5000)}) {
        std::vector<std::atomic<int>> seen(n);
        parallel_for(n, grain, [&](std::size_t b, std::size_t e) {
          ASSERT_LT(b, e);
          ASSERT_LE(e, n);
          for (std::size_t i = b; i < e; ++i) seen[i].fetch_add(1);
        }, threads);
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(seen[i].load(), 1) << "i " << i << " n " << n << " grain " << grain << " threads " << threads;
      }
    }
  }
}

TEST(Parallel, ChunksDependOnNAndGrainOnly) {
  const std::size_t n = 1001, grain = 37;
  std::set<std::pair<std::size_t, std::size_t>> ref;
  for (std::size_t b = 0; b < n; b += grain) ref.insert({b, std::min(n, b + grain)});
  for (int threads : {1, 2, 3, 8}) {
    std::mutex m;
    std::set<std::pair<std::size_t, std::size_t>> got;
    parallel_for(n, grain, [&](std::size_t b, std::size_t e) {
      std::lock_guard<std::mutex> lk(m);
      got.insert({b, e});
    }, threads);
    EXPECT_EQ(got, ref) << threads << " threads";
  }
}

TEST(Parallel, EmptyRangeRunsNothing) {
  for (int threads : {0, 1, 2, 8}) {
    int calls = 0;
    parallel_for(0, 16, [&](std::size_t, std::size_t) { ++calls; }, threads);
    EXPECT_EQ(calls, 0);
    EXPECT_EQ(parallel_reduce(0, 4, 5.0, [](std::size_t, std::size_t) { return 1.0; },
                              [](double a, double b) { return a + b; }, threads),
              5.0);
  }
}

TEST(Parallel, OneThreadRunsInlineInOrder) {
  const auto self = std::this_thread::get_id();
  std::vector<std::size_t> begins;
  parallel_for(100, 10, [&](std::size_t b, std::size_t) {
    EXPECT_EQ(std::this_thread::get_id(), self);
    begins.push_back(b);
  }, 1);
  ASSERT_EQ(begins.size(), 10u);
  for (std::size_t k = 0; k < begins.size(); ++k) EXPECT_EQ(begins[k], 10 * k);
}

TEST(Parallel, ReductionIndependentOfThreadCount) {
  // A float sum whose value depends on the order of the additions.
  const std::size_t n = 200000;
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = float(std::sin(0.37 * double(i)) * std::pow(10.0, double(i % 7)));
  auto sum = [&](int threads) {
    return parallel_reduce(n, 1000, 0.f, [&](std::size_t b, std::size_t e) {
      float s = 0.f;
      for (std::size_t i = b; i < e; ++i) s += v[i];
      return s;
    }, [](float a, float b) { return a + b; }, threads);
  };
  // The chunk-ordered sum, computed serially here.
  float ref = 0.f;
  for (std::size_t b = 0; b < n; b += 1000) {
    float s = 0.f;
    for (std::size_t i = b; i < std::min(n, b + 1000); ++i) s += v[i];
    ref += s;
  }
  for (int threads : {1, 2, 3, 8})
    for (int rep = 0; rep < 5; ++rep) EXPECT_EQ(sum(threads), ref) << threads << " threads";
}

TEST(Parallel, SlotsAreDistinctAmongConcurrentChunks) {
  for (int threads : {2, 3, 8}) {
    std::vector<std::atomic<int>> busy(static_cast<std::size_t>(threads));
    std::atomic<bool> ok{true};
    parallel_for_slot(400, 1, [&](int slot, std::size_t, std::size_t) {
      if (slot < 0 || slot >= threads) {
        ok = false;
        return;
      }
      if (busy[slot].fetch_add(1) != 0) ok = false;
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      busy[slot].fetch_sub(1);
    }, threads);
    EXPECT_TRUE(ok) << threads << " threads";
  }
}

TEST(Parallel, RegionBarrierSeparatesPhases) {
  for (int threads : {1, 2, 3, 8}) {
    const int phases = 200;
    std::vector<std::atomic<int>> count(phases);
    std::atomic<bool> ok{true};
    std::atomic<int> team{0};
    parallel_region(threads, [&](int tid, int nt, Barrier& bar) {
      if (tid == 0) team = nt;
      for (int p = 0; p < phases; ++p) {
        count[p].fetch_add(1);
        bar.wait();
        // Every member has arrived at phase p, none has gone past it.
        if (count[p].load() != nt) ok = false;
        if (p + 1 < phases && count[p + 1].load() != 0) ok = false;
        bar.wait();
      }
    });
    EXPECT_EQ(team.load(), threads);
    EXPECT_TRUE(ok) << threads << " threads";
    for (int p = 0; p < phases; ++p) EXPECT_EQ(count[p].load(), threads);
  }
}

TEST(Parallel, RegionRunsAllMembersAtOnce) {
  // Member t waits for member t+1's flag: only possible if all run at once.
  const int threads = 4;
  std::vector<std::atomic<int>> flag(threads);
  parallel_region(threads, [&](int tid, int nt, Barrier& bar) {
    flag[tid] = 1;
    if (tid + 1 < nt)
      while (!flag[tid + 1].load()) std::this_thread::yield();
    bar.wait();
  });
  for (int t = 0; t < threads; ++t) EXPECT_EQ(flag[t].load(), 1);
}

TEST(Parallel, NestedCallsRunSeriallyInsideATask) {
  std::atomic<int> inner_total{0};
  std::atomic<bool> serial{true};
  parallel_for(8, 1, [&](std::size_t, std::size_t) {
    EXPECT_TRUE(in_parallel());
    EXPECT_EQ(max_threads(), 1);
    const auto self = std::this_thread::get_id();
    parallel_for(100, 1, [&](std::size_t b, std::size_t e) {
      if (std::this_thread::get_id() != self) serial = false;
      inner_total += int(e - b);
    }, 4);
    parallel_region(4, [&](int, int nt, Barrier& bar) {
      if (nt != 1) serial = false;
      bar.wait();
    });
  }, 4);
  EXPECT_EQ(inner_total.load(), 800);
  EXPECT_TRUE(serial);
  EXPECT_FALSE(in_parallel());
}

TEST(Parallel, ExceptionReachesTheCaller) {
  for (int threads : {1, 2, 8}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(parallel_for(1000, 1, [&](std::size_t b, std::size_t) {
      ++ran;
      if (b == 10) throw std::runtime_error("chunk 10");
    }, threads), std::runtime_error);
    EXPECT_GE(ran.load(), 11);
    // The pool still works afterwards.
    std::atomic<int> n{0};
    parallel_for(100, 1, [&](std::size_t, std::size_t) { ++n; }, threads);
    EXPECT_EQ(n.load(), 100);
  }
}

TEST(Parallel, ExceptionInRegionUnblocksTheBarrier) {
  for (int threads : {2, 3}) {
    try {
      parallel_region(threads, [&](int tid, int, Barrier& bar) {
        if (tid == 1) throw std::logic_error("member 1");
        for (int p = 0; p < 10; ++p) bar.wait();  // would wait forever for member 1
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::logic_error& e) {
      EXPECT_STREQ(e.what(), "member 1");
    }
  }
}

TEST(Parallel, ThreadCountScopeSetsAndRestores) {
  const int before = max_threads();
  {
    ThreadCountScope s(3);
    EXPECT_EQ(max_threads(), 3);
    std::mutex m;
    std::set<std::thread::id> ids;
    parallel_for(64, 1, [&](std::size_t, std::size_t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::lock_guard<std::mutex> lk(m);
      ids.insert(std::this_thread::get_id());
    });
    EXPECT_LE(ids.size(), 3u);
    {
      ThreadCountScope one(1);
      EXPECT_EQ(max_threads(), 1);
    }
    EXPECT_EQ(max_threads(), 3);
  }
  EXPECT_EQ(max_threads(), before);
  EXPECT_GE(default_threads(), 1);
  set_max_threads(0);
  EXPECT_EQ(max_threads(), default_threads());
}

// Run by DefaultThreadsFromTheEnvironment in a child process with
// DCURVES_THREADS set (without it, it checks nothing).
TEST(Parallel, EnvChild) {
  const char* e = std::getenv("DCURVES_THREADS_EXPECT");
  if (!e) GTEST_SKIP() << "run by Parallel.DefaultThreadsFromTheEnvironment";
  EXPECT_EQ(default_threads(), std::atoi(e));
  EXPECT_EQ(max_threads(), std::atoi(e));
}

TEST(Parallel, DefaultThreadsFromTheEnvironment) {
  // {DCURVES_THREADS, expected default}: a positive integer wins; anything
  // else falls back to the CPU count (the parent's default).
  const std::string cpus = std::to_string(default_threads());
  for (const auto& [value, expect] : {std::pair<std::string, std::string>{"3", "3"}, {"1", "1"},
                                      {"0", cpus}, {"abc", cpus}, {"-2", cpus}}) {
    std::string a0 = "/proc/self/exe", a1 = "--gtest_filter=Parallel.EnvChild";
    char* argv[] = {a0.data(), a1.data(), nullptr};
    std::string e1 = "DCURVES_THREADS=" + value, e2 = "DCURVES_THREADS_EXPECT=" + expect;
    char* envp[] = {e1.data(), e2.data(), nullptr};
    pid_t pid;
    ASSERT_EQ(posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, envp), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "DCURVES_THREADS=" << value;
  }
}

TEST(Parallel, SettingIsPerThread) {
  ThreadCountScope s(5);
  int other = 0;
  std::thread t([&] { other = max_threads(); });
  t.join();
  EXPECT_EQ(other, default_threads());
  EXPECT_EQ(max_threads(), 5);
}

TEST(Parallel, ConcurrentCallersDoNotDeadlock) {
  // Several user threads run regions with barriers at once: each gets its
  // own team (the pool grows), none waits on another's members.
  std::vector<std::thread> users;
  std::atomic<int> done{0};
  for (int u = 0; u < 4; ++u)
    users.emplace_back([&] {
      for (int rep = 0; rep < 50; ++rep) {
        parallel_region(3, [&](int, int, Barrier& bar) {
          for (int p = 0; p < 5; ++p) bar.wait();
        });
        parallel_for(100, 7, [&](std::size_t, std::size_t) {}, 3);
      }
      ++done;
    });
  for (auto& t : users) t.join();
  EXPECT_EQ(done.load(), 4);
}

TEST(Parallel, IdleWorkersSleep) {
  // After a parallel call, the workers block: the process uses (almost) no
  // CPU while the caller sleeps.
  parallel_for(1000, 1, [](std::size_t, std::size_t) {}, 4);
  const std::clock_t c0 = std::clock();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  EXPECT_LT(cpu, 0.02) << "CPU seconds used by idle workers in 0.2 s";
}

}  // namespace
}  // namespace dcurves
