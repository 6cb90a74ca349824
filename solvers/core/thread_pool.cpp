#include "core/thread_pool.h"

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <stdexcept>
#include <system_error>

namespace lumiflow {
namespace {

// How long a thread spins before it sleeps in the kernel. A worker spins this long for the
// next job after it leaves one: a grid step opens a loop every few tens of microseconds, and
// waking a sleeping thread takes the kernel about as long. A caller spins as long for the workers that joined
// (each is running one chunk). Spinning longer steals the core from whoever else needs it.
// Passive (set_passive): no spinning, for threads that share cores with other processes or
// with each other, where a spinning thread takes the core from the one it waits for.
constexpr auto kWorkerSpin = std::chrono::microseconds(100);
constexpr auto kCallerSpin = std::chrono::microseconds(50);
// A job whose threads outnumber the free cores (set_free_cores) waits passively too: its
// threads share a core, and a spinning one takes it from the one it waits for.
std::atomic<bool> g_passive{false};
std::atomic<int> g_free_cores{INT_MAX};
std::atomic<bool> g_job_passive{false};  // the last job's threads outnumber the free cores
bool passive() { return g_passive.load(std::memory_order_relaxed) || g_job_passive.load(std::memory_order_relaxed); }
bool outnumbers_free_cores(int threads) { return threads > g_free_cores.load(std::memory_order_relaxed); }
std::chrono::nanoseconds worker_spin() { return passive() ? std::chrono::nanoseconds(0) : kWorkerSpin; }
std::chrono::nanoseconds caller_spin() { return passive() ? std::chrono::nanoseconds(0) : kCallerSpin; }
// How long a team waits for its workers to join before it starts without the others.
constexpr auto kTeamFormation = std::chrono::microseconds(50);
// A worker that holds a chunk when the scheduler takes its core away (another process wants
// it) keeps the caller waiting until it runs again, a scheduler slice (milliseconds). When the
// caller of a job waited that long, longer than it worked in the job itself, the loops of the
// next kBackOff run on the calling thread alone, then the workers are tried again: stalls then
// cost at most about one scheduler slice per kBackOff. The results are the same bits either way.
constexpr auto kStall = std::chrono::microseconds(500);
constexpr auto kBackOff = std::chrono::milliseconds(50);

constexpr std::uint32_t kClosed = 0xffffffffu;

thread_local int tl_threads = 0;  // 0: the default
thread_local bool tl_inside = false;
thread_local int tl_index = 0;
thread_local bool tl_in_team = false;
// The time the calling thread of a team has waited at its barriers (a stall shows there, not
// at the team's end).
thread_local std::chrono::steady_clock::duration tl_barrier_wait{};
std::atomic<bool> g_stall{false};

struct TeamAbort {};  // unwinds the other members of a team one of which threw

// Marks the thread as inside a job's chunks for the scope (loops started there run inline).
class InsideScope {
 public:
  InsideScope() : previous_(tl_inside) { tl_inside = true; }
  ~InsideScope() { tl_inside = previous_; }
  InsideScope(const InsideScope&) = delete;
  InsideScope& operator=(const InsideScope&) = delete;

 private:
  bool previous_;
};

int default_threads() {
  static const int n = [] {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }();
  return n;
}

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected) {
  ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, expected, nullptr, nullptr, 0);
}
void futex_wake(std::atomic<std::uint32_t>& word) {
  ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Spins until done() or the budget is spent; returns done().
template <class Done>
bool spin_until(Done&& done, std::chrono::nanoseconds budget) {
  const auto start = std::chrono::steady_clock::now();
  for (unsigned i = 1;; ++i) {
    if (done()) return true;
    cpu_relax();
    if (i % 64 == 0 && std::chrono::steady_clock::now() - start > budget) return done();
  }
}

// Waits until word != value: spins, then sleeps on the word; `sleepers` counts the sleepers,
// so that the writer calls into the kernel only when someone sleeps.
void wait_while_equal(std::atomic<std::uint32_t>& word, std::uint32_t value, std::atomic<std::uint32_t>& sleepers,
                      std::chrono::nanoseconds spin) {
  if (spin_until([&] { return word.load(std::memory_order_acquire) != value; }, spin)) return;
  while (true) {
    sleepers.fetch_add(1, std::memory_order_seq_cst);
    if (word.load(std::memory_order_seq_cst) == value) futex_wait(word, value);
    sleepers.fetch_sub(1, std::memory_order_seq_cst);
    if (word.load(std::memory_order_acquire) != value) return;
  }
}

// Stores into word and wakes its sleepers (the other half of wait_while_equal).
void store_and_wake(std::atomic<std::uint32_t>& word, std::uint32_t value, std::atomic<std::uint32_t>& sleepers) {
  word.store(value, std::memory_order_seq_cst);
  if (sleepers.load(std::memory_order_seq_cst) > 0) futex_wake(word);
}

}  // namespace

int max_threads() { return tl_threads > 0 ? tl_threads : default_threads(); }
void set_max_threads(int threads) { tl_threads = threads > 0 ? threads : 0; }
bool inside_parallel_region() { return tl_inside; }
int thread_index() { return tl_index; }

ThreadPool& ThreadPool::instance() {
  static ThreadPool* pool = new ThreadPool;  // never destroyed: its workers sleep through exit
  return *pool;
}

bool ThreadPool::stall_workers_for_testing(bool stall) { return g_stall.exchange(stall); }
void ThreadPool::set_passive(bool passive) { g_passive.store(passive); }
void ThreadPool::set_free_cores(int cores) { g_free_cores.store(cores > 0 ? cores : INT_MAX); }

// Starts workers up to `workers`; returns how many of them there are (fewer when the system refuses
// a thread: the loops then run on the threads it has).
int ThreadPool::ensure_workers(int workers) {
  std::lock_guard lock(grow_);
  try {
    for (; started_ < workers; ++started_) workers_->emplace_back(&ThreadPool::worker_loop, this, started_ + 1, epoch_);
  } catch (const std::system_error&) {
  }
  return std::min(started_, workers);
}

// Worker `index`: waits for a job newer than `seen`, joins it if it has a place, leaves it.
void ThreadPool::worker_loop(int index, std::uint32_t seen) {
  tl_inside = true;
  tl_index = index;
  while (true) {
    wait_while_equal(posted_.value, seen, sleepers_.value, worker_spin());
    seen = posted_.value.load(std::memory_order_acquire);
    while (g_stall.load(std::memory_order_acquire)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::uint32_t member = 0;
    if (!try_join(index, member)) continue;
    if (kind_.load(std::memory_order_relaxed) == Kind::Chunks) work_chunks(index);
    else work_team(static_cast<int>(member));
    left_.value.fetch_add(1, std::memory_order_seq_cst);
    if (caller_waiting_.value.load(std::memory_order_seq_cst)) futex_wake(left_.value);
  }
}

// Opens the job whose fields the caller has written; the previous job is closed and every
// worker that joined it has left.
void ThreadPool::post(Kind kind, int participants) {
  kind_.store(kind, std::memory_order_relaxed);
  participants_.store(participants, std::memory_order_relaxed);
  failed_.store(false, std::memory_order_relaxed);
  error_ = nullptr;
  left_.value.store(0, std::memory_order_relaxed);
  ++epoch_;
  ticket_.store(static_cast<std::uint64_t>(epoch_) << 32, std::memory_order_release);
  store_and_wake(posted_.value, epoch_, sleepers_.value);
}

// A worker joins the open job if it has a place in it. The job's fields are read before the
// compare-and-swap on the ticket that was read first: if the caller has closed the job (and
// may be writing the next one's fields) since, the swap fails.
bool ThreadPool::try_join(int index, std::uint32_t& member) {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while (true) {
    const std::uint32_t joined = static_cast<std::uint32_t>(t);
    if (joined == kClosed) return false;
    const Kind kind = kind_.load(std::memory_order_relaxed);
    const int participants = participants_.load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (kind == Kind::Chunks ? index >= participants : static_cast<int>(joined) + 1 >= participants) return false;
    if (ticket_.compare_exchange_weak(t, t + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
      member = joined + 1;
      return true;
    }
  }
}

// Closes the open job to workers (none joins after this) and returns how many joined.
std::uint32_t ThreadPool::close_job() {
  const std::uint64_t old = ticket_.exchange((static_cast<std::uint64_t>(epoch_) << 32) | kClosed, std::memory_order_acq_rel);
  const std::uint32_t joined = static_cast<std::uint32_t>(old);
  // The fields of the next job are written after this fence (see try_join).
  std::atomic_thread_fence(std::memory_order_release);
  return joined;
}

std::ptrdiff_t ThreadPool::take(int share, bool front) {
  std::atomic<std::uint64_t>& r = shares_[share].range;
  std::uint64_t v = r.load(std::memory_order_relaxed);
  while (true) {
    const std::uint64_t b = v & 0xffffffffu, e = v >> 32;
    if (b >= e) return -1;
    const std::uint64_t next = front ? (b + 1) | (e << 32) : b | ((e - 1) << 32);
    if (r.compare_exchange_weak(v, next, std::memory_order_acq_rel, std::memory_order_relaxed))
      return static_cast<std::ptrdiff_t>(front ? b : e - 1);
  }
}

void ThreadPool::record_failure() {
  {
    std::lock_guard lock(error_mutex_);
    if (!error_) error_ = std::current_exception();
  }
  failed_.store(true, std::memory_order_seq_cst);
  if (kind_.load(std::memory_order_relaxed) == Kind::Team) {  // release the members at a barrier
    barrier_generation_.value.fetch_add(1, std::memory_order_seq_cst);
    futex_wake(barrier_generation_.value);
  }
}

// Owner first: the participant's own share from the front, then the others' from the back.
// After a failure the remaining chunks are still taken, but not run.
void ThreadPool::work_chunks(int participant) {
  const int participants = participants_.load(std::memory_order_relaxed);
  const ChunkFn fn = chunk_fn_.load(std::memory_order_relaxed);
  void* const context = context_.load(std::memory_order_relaxed);
  auto run_one = [&](std::ptrdiff_t c) {
    if (failed_.load(std::memory_order_relaxed)) return;
    try {
      fn(context, c);
    } catch (...) {
      record_failure();
    }
  };
  for (std::ptrdiff_t c; (c = take(participant, true)) >= 0;) run_one(c);
  for (int k = 1; k < participants; ++k)
    for (std::ptrdiff_t c; (c = take((participant + k) % participants, false)) >= 0;) run_one(c);
}

void ThreadPool::work_team(int member) {
  // The caller publishes the team's size when it closes the team.
  int members;
  while ((members = team_size_.load(std::memory_order_acquire)) == 0) std::this_thread::yield();
  tl_in_team = true;
  try {
    member_fn_.load(std::memory_order_relaxed)(context_.load(std::memory_order_relaxed), member, members);
  } catch (const TeamAbort&) {
  } catch (...) {
    record_failure();
  }
  tl_in_team = false;
}

void ThreadPool::team_barrier() {
  if (tl_in_team) instance().team_wait_barrier();
}

void ThreadPool::team_wait_barrier() {
  const std::uint32_t members = static_cast<std::uint32_t>(team_size_.load(std::memory_order_relaxed));
  const std::uint32_t generation = barrier_generation_.value.load(std::memory_order_acquire);
  if (failed_.load(std::memory_order_acquire)) throw TeamAbort{};
  if (barrier_arrived_.value.fetch_add(1, std::memory_order_acq_rel) + 1 == members) {
    barrier_arrived_.value.store(0, std::memory_order_relaxed);
    store_and_wake(barrier_generation_.value, generation + 1, barrier_sleepers_.value);
  } else {
    const auto waiting = std::chrono::steady_clock::now();
    wait_while_equal(barrier_generation_.value, generation, barrier_sleepers_.value, caller_spin());
    if (tl_index == 0) tl_barrier_wait += std::chrono::steady_clock::now() - waiting;
  }
  if (failed_.load(std::memory_order_acquire)) throw TeamAbort{};
}

namespace {
// Waits until `left` reaches `joined`; the workers wake the caller when it sleeps.
void wait_for_leavers(std::atomic<std::uint32_t>& left, std::uint32_t joined, std::atomic<std::uint32_t>& caller_waiting) {
  if (spin_until([&] { return left.load(std::memory_order_acquire) == joined; }, caller_spin())) return;
  while (true) {
    caller_waiting.store(1, std::memory_order_seq_cst);
    const std::uint32_t v = left.load(std::memory_order_seq_cst);
    if (v == joined) break;
    futex_wait(left, v);
  }
  caller_waiting.store(0, std::memory_order_relaxed);
}

// The first exception of the job, once it is over.
void rethrow_if(std::exception_ptr& error) {
  if (!error) return;
  std::exception_ptr e = error;
  error = nullptr;
  std::rethrow_exception(e);
}
}  // namespace

bool ThreadPool::backing_off() const {
  return std::chrono::steady_clock::now().time_since_epoch().count() < serial_until_.load(std::memory_order_relaxed);
}

void ThreadPool::note_wait(std::chrono::steady_clock::time_point start, std::chrono::steady_clock::time_point worked,
                           std::chrono::steady_clock::time_point end) {
  if (end - worked > kStall && end - worked > worked - start)
    serial_until_.store((end + kBackOff).time_since_epoch().count(), std::memory_order_relaxed);
}

void ThreadPool::run(std::ptrdiff_t chunks, int threads, ChunkFn fn, void* context) {
  if (chunks <= 0) return;
  if (chunks >= std::ptrdiff_t{1} << 31) throw std::length_error("ThreadPool::run: more than 2^31 chunks");
  threads = static_cast<int>(std::min<std::ptrdiff_t>({threads, kMaxParticipants, chunks}));
  if (threads > 1 && !tl_inside) g_job_passive.store(outnumbers_free_cores(threads), std::memory_order_relaxed);
  std::unique_lock lock(submit_, std::defer_lock);
  if (threads > 1 && !tl_inside && !backing_off() && lock.try_lock()) threads = ensure_workers(threads - 1) + 1;
  if (!lock.owns_lock() || threads == 1) {
    InsideScope inside;
    for (std::ptrdiff_t c = 0; c < chunks; ++c) fn(context, c);
    return;
  }
  // Share p is [chunks·p/threads, chunks·(p+1)/threads).
  for (int p = 0; p < threads; ++p) {
    const auto b = static_cast<std::uint64_t>(chunks * p / threads), e = static_cast<std::uint64_t>(chunks * (p + 1) / threads);
    shares_[p].range.store(b | (e << 32), std::memory_order_relaxed);
  }
  chunk_fn_.store(fn, std::memory_order_relaxed);
  context_.store(context, std::memory_order_relaxed);
  post(Kind::Chunks, threads);
  const auto start = std::chrono::steady_clock::now();
  tl_inside = true;
  work_chunks(0);
  tl_inside = false;
  // Every chunk is taken; wait for the workers that joined to finish theirs.
  const std::uint32_t joined = close_job();
  const auto worked = std::chrono::steady_clock::now();
  wait_for_leavers(left_.value, joined, caller_waiting_.value);
  note_wait(start, worked, std::chrono::steady_clock::now());
  rethrow_if(error_);
}

void ThreadPool::run_team(int threads, MemberFn f, void* context) {
  threads = std::min(threads, kMaxParticipants);
  // A team's members wait for each other at its barriers.
  if (g_passive.load(std::memory_order_relaxed) || outnumbers_free_cores(threads)) threads = 1;
  std::unique_lock lock(submit_, std::defer_lock);
  if (threads > 1 && !tl_inside && !backing_off() && lock.try_lock()) threads = ensure_workers(threads - 1) + 1;
  if (!lock.owns_lock() || threads == 1) {
    InsideScope inside;
    f(context, 0, 1);
    return;
  }
  member_fn_.store(f, std::memory_order_relaxed);
  context_.store(context, std::memory_order_relaxed);
  team_size_.store(0, std::memory_order_relaxed);
  barrier_arrived_.value.store(0, std::memory_order_relaxed);
  post(Kind::Team, threads);
  // The team: the workers that join within the formation window.
  const auto wanted = static_cast<std::uint32_t>(threads - 1);
  spin_until([&] { return static_cast<std::uint32_t>(ticket_.load(std::memory_order_acquire)) >= wanted; }, kTeamFormation);
  const std::uint32_t joined = close_job();
  team_size_.store(static_cast<int>(joined) + 1, std::memory_order_release);
  const auto start = std::chrono::steady_clock::now();
  tl_inside = tl_in_team = true;
  tl_barrier_wait = {};
  try {
    f(context, 0, static_cast<int>(joined) + 1);
  } catch (const TeamAbort&) {
  } catch (...) {
    record_failure();
  }
  tl_inside = tl_in_team = false;
  // The caller's barrier waits count as waiting, not as its work: the team's members wait for
  // the slowest at every barrier.
  const auto worked = std::chrono::steady_clock::now() - tl_barrier_wait;
  wait_for_leavers(left_.value, joined, caller_waiting_.value);
  note_wait(start, worked, std::chrono::steady_clock::now());
  rethrow_if(error_);
}

}  // namespace lumiflow
