// SPDX-License-Identifier: GPL-3.0-or-later
// The process-wide thread pool (include/dcurves/core/parallel.h).
//
// Each worker has a mailbox: state Idle → Assigned (a caller gave it a job)
// → Running (it took the job). A caller takes idle workers (starting new
// ones when there are too few), assigns them its job, works on the job
// itself, then takes back the workers that have not started yet (the work
// is all claimed: they would find nothing) and waits for the others. A
// waiting thread spins kSpin, then sleeps on a futex.
#include <dcurves/core/parallel.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#if defined(__EMSCRIPTEN_PTHREADS__)
#include <emscripten/threading.h>
#endif
#if defined(__linux__)
#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dcurves {
namespace {

// Spin before sleeping: long enough to bridge the gap between two
// back-to-back parallel loops or the phases of a barrier, short enough to
// cost nothing measurable on a busy machine.
constexpr auto kSpin = std::chrono::microseconds(20);

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Sleeps while *a == v (spurious returns allowed); wake_all wakes sleepers.
void futex_wait(std::atomic<int>& a, int v) {
#if defined(__EMSCRIPTEN_PTHREADS__)
  // WebAssembly threads (web/, DCURVES_WEB_THREADS): Atomics.wait, or a
  // spin on the browser's main thread, where waiting is not allowed.
  emscripten_futex_wait(reinterpret_cast<int*>(&a), std::uint32_t(v), INFINITY);
#elif defined(__linux__)
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAIT_PRIVATE, v, nullptr, nullptr, 0);
#else
  a.wait(v);
#endif
}
void futex_wake_all(std::atomic<int>& a) {
#if defined(__EMSCRIPTEN_PTHREADS__)
  emscripten_futex_wake(reinterpret_cast<int*>(&a), INT_MAX);
#elif defined(__linux__)
  syscall(SYS_futex, reinterpret_cast<int*>(&a), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#else
  a.notify_all();
#endif
}

// Spins up to kSpin while pred() is false; returns pred().
template <class P>
bool spin_until(P&& pred) {
  if (pred()) return true;
  const auto end = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int k = 0; k < 32; ++k) {
      relax();
      if (pred()) return true;
    }
    if (std::chrono::steady_clock::now() >= end) return pred();
  }
}

#if defined(__EMSCRIPTEN_PTHREADS__)
constexpr int kWebMaxThreads = 8;  // = PTHREAD_POOL_SIZE's bound, web/CMakeLists.txt
#endif

thread_local int tl_setting = 0;     // set_max_threads
thread_local bool tl_in_task = false;  // inside a task (workers: always)

struct Job {
  detail::TaskFn fn;
  void* ctx;
  std::size_t tasks;
  bool team;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  // Assigned workers not finished; kSleeping: the caller sleeps on it.
  std::atomic<int> active{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  bool broken = false;  // a BarrierBroken was seen

  void call(int slot, std::size_t t) {
    try {
      fn(ctx, slot, t);
    } catch (const detail::BarrierBroken&) {
      std::lock_guard<std::mutex> lk(error_mutex);
      broken = true;
      stop.store(true, std::memory_order_relaxed);
    } catch (...) {
      std::lock_guard<std::mutex> lk(error_mutex);
      if (!error) error = std::current_exception();
      stop.store(true, std::memory_order_relaxed);
    }
  }
  void participate(int slot) {
    if (team) {
      call(slot, std::size_t(slot));
      return;
    }
    while (!stop.load(std::memory_order_relaxed)) {
      const std::size_t t = next.fetch_add(1, std::memory_order_relaxed);
      if (t >= tasks) break;
      call(slot, t);
    }
  }
};
constexpr int kSleeping = 1 << 30;

// Worker states: idle, running, or assigned with a ticket (>= 2, unique
// among recent assignments) so a caller takes back only its own assignment.
enum : int { kIdle = 0, kRunning = 1 };
inline bool assigned(int s) { return s >= 2; }
int new_ticket() {
  static std::atomic<unsigned> n{0};
  return 2 + int(n.fetch_add(1, std::memory_order_relaxed) & 0x3fffffffu);
}

struct Worker {
  std::atomic<int> state{kIdle};
  std::atomic<int> sleeping{0};
  Job* job = nullptr;
  int slot = 0;
};

class Pool {
 public:
  // Up to n workers, n of them when `all` (else as many as could start).
  std::vector<Worker*> take(int n, bool all) {
    std::vector<Worker*> got;
    got.reserve(std::size_t(n));
    std::lock_guard<std::mutex> lk(m_);
    while (int(got.size()) < n && !idle_.empty()) {
      got.push_back(idle_.back());
      idle_.pop_back();
    }
    while (int(got.size()) < n) {
      auto w = std::make_unique<Worker>();
      try {
        std::thread(&Pool::loop, this, w.get()).detach();
      } catch (...) {
        if (!all) break;
        for (Worker* x : got) idle_.push_back(x);
        throw;
      }
      got.push_back(w.get());
      all_.push_back(std::move(w));
    }
    return got;
  }
  void give_back(Worker* w) {
    std::lock_guard<std::mutex> lk(m_);
    idle_.push_back(w);
  }
  // Returns the assignment's ticket.
  static int assign(Worker* w, Job* j, int slot) {
    w->job = j;
    w->slot = slot;
    const int ticket = new_ticket();
    w->state.store(ticket, std::memory_order_seq_cst);
    if (w->sleeping.load(std::memory_order_seq_cst)) futex_wake_all(w->state);
    return ticket;
  }

 private:
  void loop(Worker* w) {
    tl_in_task = true;
    for (;;) {
      if (!spin_until([&] { return assigned(w->state.load(std::memory_order_acquire)); })) {
        w->sleeping.store(1, std::memory_order_seq_cst);
        while (!assigned(w->state.load(std::memory_order_seq_cst))) futex_wait(w->state, kIdle);
        w->sleeping.store(0, std::memory_order_relaxed);
      }
      int expected = w->state.load(std::memory_order_acquire);
      if (!assigned(expected) ||
          !w->state.compare_exchange_strong(expected, kRunning, std::memory_order_acq_rel))
        continue;
      Job* j = w->job;
      j->participate(w->slot);
      w->state.store(kIdle, std::memory_order_release);
      give_back(w);
      finish(*j);  // j may be gone after this
    }
  }

 public:
  // One assigned worker is done (the last use of j by that worker).
  static void finish(Job& j) {
    if (j.active.fetch_sub(1, std::memory_order_acq_rel) == (kSleeping | 1)) futex_wake_all(j.active);
  }

 private:
  std::mutex m_;
  std::vector<Worker*> idle_;
  std::vector<std::unique_ptr<Worker>> all_;
};

Pool& pool() {
  static Pool* p = new Pool;  // never destroyed: workers may outlive static destructors
  return *p;
}

}  // namespace

int default_threads() {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  return 1;
#endif
  static const int n = [] {
#if defined(__EMSCRIPTEN_PTHREADS__)
    // The module's pool of Web Workers is made at start-up (web/CMakeLists.txt,
    // PTHREAD_POOL_SIZE: the same bound); a thread beyond it would start only
    // after the caller returned to the event loop, which it does not.
    return std::clamp(int(std::thread::hardware_concurrency()), 1, kWebMaxThreads);
#endif
    if (const char* e = std::getenv("DCURVES_THREADS")) {
      char* end = nullptr;
      const long v = std::strtol(e, &end, 10);
      if (end != e && *end == '\0' && v > 0) return int(std::min<long>(v, 1024));
    }
#if defined(__linux__)
    cpu_set_t set;  // the CPUs this process may run on (taskset, cgroups)
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
#endif
    return std::max(1, int(std::thread::hardware_concurrency()));
  }();
  return n;
}

int max_threads() {
  if (tl_in_task) return 1;
  return tl_setting > 0 ? tl_setting : default_threads();
}

void set_max_threads(int threads) { tl_setting = std::max(threads, 0); }

bool in_parallel() { return tl_in_task; }

void Barrier::wait() {
  if (broken_.load(std::memory_order_acquire)) throw detail::BarrierBroken{};
  const int gen = generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) == count_ - 1) {
    arrived_.store(0, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_seq_cst);
    if (sleepers_.load(std::memory_order_seq_cst) > 0) futex_wake_all(generation_);
    return;
  }
  if (!spin_until([&] { return generation_.load(std::memory_order_acquire) != gen; })) {
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation_.load(std::memory_order_seq_cst) == gen) futex_wait(generation_, gen);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }
  if (broken_.load(std::memory_order_acquire)) throw detail::BarrierBroken{};
}

void Barrier::cancel() {
  broken_.store(true, std::memory_order_seq_cst);
  generation_.fetch_add(1, std::memory_order_seq_cst);
  futex_wake_all(generation_);
}

namespace detail {

int thread_setting() { return tl_setting; }

int team_size(int threads, std::size_t tasks) {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  return 1;  // WebAssembly without threads (web/): every loop on the caller
#endif
  if (tl_in_task) return 1;
#if defined(__EMSCRIPTEN_PTHREADS__)
  const int t = std::min(threads > 0 ? threads : max_threads(), default_threads());  // the worker pool's size
#else
  const int t = threads > 0 ? threads : max_threads();
#endif
  return int(std::min<std::size_t>(std::size_t(std::max(t, 1)), tasks));
}

void run(std::size_t tasks, int threads, bool team, TaskFn task, void* ctx) {
  Job j;
  j.fn = task;
  j.ctx = ctx;
  j.tasks = tasks;
  j.team = team;
  std::vector<Worker*> got = pool().take(threads - 1, team);
  j.active.store(int(got.size()), std::memory_order_relaxed);
  std::vector<int> tickets(got.size());
  for (std::size_t i = 0; i < got.size(); ++i) tickets[i] = Pool::assign(got[i], &j, int(i) + 1);
  tl_in_task = true;
  j.participate(0);
  tl_in_task = false;
  if (!team) {  // workers not started yet would find nothing left: take them back
    for (std::size_t i = 0; i < got.size(); ++i) {
      int expected = tickets[i];
      if (got[i]->state.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) {
        pool().give_back(got[i]);
        Pool::finish(j);
      }
    }
  }
  const auto done = [&] { return (j.active.load(std::memory_order_acquire) & ~kSleeping) == 0; };
  if (!spin_until(done)) {
    for (;;) {
      int v = j.active.load(std::memory_order_acquire);
      if ((v & ~kSleeping) == 0) break;
      if (!(v & kSleeping) && !j.active.compare_exchange_weak(v, v | kSleeping, std::memory_order_acq_rel))
        continue;
      futex_wait(j.active, v | kSleeping);
    }
  }
  if (j.error) std::rethrow_exception(j.error);
}

}  // namespace detail
}  // namespace dcurves
