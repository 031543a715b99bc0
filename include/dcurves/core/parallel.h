// SPDX-License-Identifier: GPL-3.0-or-later
// The thread pool every dcurves module runs its parallel loops on.
//
// One process-wide pool of worker threads, created on first use and grown
// when a call asks for more. Idle workers spin a few microseconds, then
// block (futex): on a machine whose cores are busy with other work they give
// their time away instead of burning it.
//
// parallel_for splits [0, n) into FIXED chunks [c·grain, (c+1)·grain) that
// depend on n and grain only, never on the thread count; the calling thread
// and the workers claim them one by one from a counter, so a descheduled
// worker holds up at most the one chunk it took. With a per-chunk result
// combined in chunk order (parallel_reduce), a result never depends on the
// number of threads.
//
// Calls made from inside a task (nested) run serially on that thread: no
// oversubscription, no deadlock. An exception thrown by a task stops the
// claiming of further chunks and is rethrown to the caller once every
// started chunk has finished (the first one thrown, if several).
#pragma once

#include <dcurves/export.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace dcurves {

// Threads a call with threads = 0 uses: $DCURVES_THREADS if set to a
// positive integer, else the number of CPUs the process may run on (its
// affinity mask on Linux, else std::thread::hardware_concurrency(); >= 1).
// Read once, on the first call.
DCURVES_API int default_threads();

// The calling thread's setting (0: default_threads()). Inside a task it is 1.
DCURVES_API int max_threads();

// Sets the calling thread's thread count for its later parallel calls
// (0: default_threads()). Other threads are not affected.
DCURVES_API void set_max_threads(int threads);

// True while the calling thread runs a task of a parallel call.
DCURVES_API bool in_parallel();

// set_max_threads for a scope; the previous setting is restored on exit.
class ThreadCountScope {
 public:
  explicit ThreadCountScope(int threads);
  ~ThreadCountScope();
  ThreadCountScope(const ThreadCountScope&) = delete;
  ThreadCountScope& operator=(const ThreadCountScope&) = delete;

 private:
  int saved_;
};

// The barrier of a parallel_region team: wait() returns once all the team's
// threads have called it (reusable: one wait per phase). If a team member
// throws, the others' wait() unwinds them too (the caller gets the first
// exception).
class DCURVES_API Barrier {
 public:
  explicit Barrier(int count) : count_(count) {}
  void wait();
  void cancel();  // breaks the barrier: every wait() throws from now on

 private:
  int count_;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<int> generation_{0};  // bumped when the last member arrives
  std::atomic<int> sleepers_{0};
  std::atomic<bool> broken_{false};
};

namespace detail {
// Runs task(ctx, slot, t) for t = 0..tasks-1 on up to `threads` threads
// (the caller included). slot: the participant's index in [0, threads),
// distinct among the threads running at once (caller: 0). team = true: all
// tasks run at once, task t on slot t (tasks == threads; parallel_region).
using TaskFn = void (*)(void* ctx, int slot, std::size_t task);
DCURVES_API void run(std::size_t tasks, int threads, bool team, TaskFn task, void* ctx);
// threads = 0 → max_threads(); inside a task → 1; at most `tasks`.
DCURVES_API int team_size(int threads, std::size_t tasks);
DCURVES_API int thread_setting();  // the raw set_max_threads value
// Thrown by a broken Barrier's wait() (never reaches the caller of run()).
struct BarrierBroken {};
}  // namespace detail

inline std::size_t chunk_count(std::size_t n, std::size_t grain) {
  grain = std::max<std::size_t>(grain, 1);
  return (n + grain - 1) / grain;
}

// f(slot, begin, end) for the chunks [c·grain, min(n, (c+1)·grain)); slot in
// [0, threads used) is unique among the chunks running at once (an index
// into per-thread scratch). threads = 0: max_threads(); 1: inline, in order.
template <class F>
void parallel_for_slot(std::size_t n, std::size_t grain, F&& f, int threads = 0) {
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t chunks = chunk_count(n, grain);
  if (chunks == 0) return;
  const int t = detail::team_size(threads, chunks);
  if (t <= 1) {
    for (std::size_t c = 0; c < chunks; ++c) f(0, c * grain, std::min(n, (c + 1) * grain));
    return;
  }
  struct Ctx {
    F* f;
    std::size_t n, grain;
  } ctx{&f, n, grain};
  detail::run(chunks, t, false, [](void* p, int slot, std::size_t c) {
    auto* x = static_cast<Ctx*>(p);
    (*x->f)(slot, c * x->grain, std::min(x->n, (c + 1) * x->grain));
  }, &ctx);
}

// f(begin, end) for the chunks of [0, n) (see parallel_for_slot).
template <class F>
void parallel_for(std::size_t n, std::size_t grain, F&& f, int threads = 0) {
  parallel_for_slot(n, grain, [&f](int, std::size_t b, std::size_t e) { f(b, e); }, threads);
}

// combine(...combine(combine(init, f(chunk 0)), f(chunk 1))..., f(last)):
// f(begin, end) -> T per chunk, combined in chunk order, so the result is
// the same for every thread count.
template <class T, class F, class C>
T parallel_reduce(std::size_t n, std::size_t grain, T init, F&& f, C&& combine, int threads = 0) {
  grain = std::max<std::size_t>(grain, 1);
  std::vector<T> part(chunk_count(n, grain), init);
  parallel_for(n, grain, [&](std::size_t b, std::size_t e) { part[b / grain] = f(b, e); }, threads);
  for (const T& p : part) init = combine(init, p);
  return init;
}

// Runs f(tid, nthreads, barrier) on a team of nthreads threads at once (the
// caller is tid 0): for code that keeps its threads across phases separated
// by barrier.wait(). nthreads = team_size(threads, threads or max_threads());
// 1 (nested, or threads = 1) runs f(0, 1, barrier) inline.
template <class F>
void parallel_region(int threads, F&& f) {
  const int want = threads > 0 ? threads : max_threads();
  const int t = detail::team_size(threads, std::size_t(std::max(want, 1)));
  Barrier bar(t);
  if (t <= 1) {
    f(0, 1, bar);
    return;
  }
  struct Ctx {
    F* f;
    Barrier* bar;
    int t;
  } ctx{&f, &bar, t};
  detail::run(std::size_t(t), t, true, [](void* p, int, std::size_t task) {
    auto* x = static_cast<Ctx*>(p);
    try {
      (*x->f)(int(task), x->t, *x->bar);
    } catch (...) {
      x->bar->cancel();  // the rest of the team must not wait for this one
      throw;
    }
  }, &ctx);
}

inline ThreadCountScope::ThreadCountScope(int threads) : saved_(detail::thread_setting()) { set_max_threads(threads); }
inline ThreadCountScope::~ThreadCountScope() { set_max_threads(saved_); }

}  // namespace dcurves
