// The process's worker threads, on which core/parallel.h runs its loops. A loop never waits
// for a thread that has not started on it: on a machine where another process holds a core,
// the thread that shares that core runs in bursts, and after each wake-up it may wait a whole
// scheduler slice. A loop that ends with a join of every thread (OpenMP's fork/join) waits for
// it in each of the hundreds of regions of a step; here the threads that are running take the
// work, and a thread that arrives after it is all taken does nothing.
//
// A job is a number of chunks, split into one contiguous share per participant (the calling
// thread is participant 0, worker w is participant w). Each participant takes chunks from the
// front of its own share, then from the back of the others' shares; front and back of a share
// are one 64-bit word, so the owner and a thief agree by compare-and-swap on who runs a chunk.
// The same participant gets the same share in every loop of a step, so its data stays in its
// core's cache unless that core falls behind. Which thread runs a chunk never changes a
// result: the loops write per index or per chunk, and the chunks are a function of the loop
// size only.
//
// The caller never waits for a worker that has not joined; it waits for one that joined and
// then lost its core while holding a chunk. After such a wait the loops run on the calling
// thread alone for a short while (thread_pool.cpp, kBackOff).
//
// A worker joins a job through the job's ticket (epoch and number of workers joined, one word):
// it reads the job, then joins by compare-and-swap on the ticket it read, so a worker that was
// asleep through whole jobs can only join the one that is open. The caller closes the ticket
// when every chunk is taken and waits only for the workers that joined (they are running a
// chunk or about to leave), never for the others.
//
// The pool is one per process, as OpenMP's runtime was: it owns threads, which are a process's
// resource. Its workers start on the first loop that needs them; a process that never runs a
// loop on several threads has no other thread (fork() without exec needs that).
#pragma once
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lumiflow {

// The threads (caller included) a loop started on this thread may use: ThreadScope's count, or
// by default the CPUs this process may run on. Per thread, as OpenMP's thread count was.
int max_threads();
void set_max_threads(int threads);

// True on a pool worker and on a thread running a job's chunks: loops started there run inline.
bool inside_parallel_region();

// 0 on a thread that is not a pool worker (the caller of a loop), w ≥ 1 on worker w.
int thread_index();

class ThreadPool {
 public:
  // The most participants of one job; more threads asked for run on this many.
  static constexpr int kMaxParticipants = 256;

  using ChunkFn = void (*)(void* context, std::ptrdiff_t chunk);

  static ThreadPool& instance();

  // run(c) for every chunk c of [0, chunks), each exactly once, on up to `threads` threads
  // (the calling one included). The first exception thrown by a chunk is rethrown here once
  // every chunk is taken (chunks not yet started then are skipped). Runs inline when
  // threads ≤ 1, on a thread inside a job, while another thread's job holds the pool, or for a
  // while after a job whose caller waited a scheduler slice for a worker (kBackOff, .cpp).
  void run(std::ptrdiff_t chunks, int threads, ChunkFn run, void* context);

  // f(t, nt) on each member t of a team of nt ≤ threads threads, which may meet at
  // team_barrier(). The team is the caller and the workers that join within a short window
  // (kTeamFormation); a worker that comes later is not waited for. nt = 1 inline.
  using MemberFn = void (*)(void* context, int member, int members);
  void run_team(int threads, MemberFn f, void* context);

  // The barrier of the team the calling thread is a member of (no-op outside a team).
  static void team_barrier();

  // Passive: waiting threads sleep at once instead of spinning first, and teams are one
  // thread. For threads that outnumber the free cores (another process holds one), where a
  // spinning thread takes the core from the thread it waits for. Off by default.
  static void set_passive(bool passive);

  // The cores no other process keeps busy, as the application sampled them (≤ 0: unknown, the
  // default). A job of more threads than that waits passively and a team runs as one thread, as
  // under set_passive, while jobs that fit keep spinning.
  static void set_free_cores(int cores);

  // Test hook: while set, a worker that sees a new job sleeps until it is cleared before it
  // tries to join it (a worker whose core is taken). Returns the previous value.
  static bool stall_workers_for_testing(bool stall);

 private:
  ThreadPool() = default;
  struct alignas(64) Share {
    std::atomic<std::uint64_t> range{0};  // front | back << 32
  };
  struct alignas(64) Counter {
    std::atomic<std::uint32_t> value{0};
  };
  enum class Kind : std::uint32_t { Chunks, Team };

  int ensure_workers(int workers);
  bool backing_off() const;
  void note_wait(std::chrono::steady_clock::time_point start, std::chrono::steady_clock::time_point worked,
                 std::chrono::steady_clock::time_point end);
  void worker_loop(int index, std::uint32_t seen);
  void post(Kind kind, int participants);
  std::uint32_t close_job();
  bool try_join(int index, std::uint32_t& member);
  void work_chunks(int participant);
  void work_team(int member);
  std::ptrdiff_t take(int share, bool front);
  void record_failure();
  void team_wait_barrier();

  std::mutex submit_;  // one job at a time; a second caller runs inline
  std::mutex grow_;
  std::vector<std::thread>* workers_ = new std::vector<std::thread>;  // never joined: they sleep at exit

  // The open job (written by the caller before the ticket opens it).
  std::atomic<std::uint64_t> ticket_{0xffffffffu};  // epoch << 32 | workers joined (0xffffffff: closed)
  std::atomic<Kind> kind_{Kind::Chunks};
  std::atomic<int> participants_{1};
  std::atomic<ChunkFn> chunk_fn_{nullptr};
  std::atomic<MemberFn> member_fn_{nullptr};
  std::atomic<void*> context_{nullptr};
  Share shares_[kMaxParticipants];
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::mutex error_mutex_;
  std::atomic<int> team_size_{0};  // 0 while the team forms

  Counter posted_;   // the open job's epoch, for the workers to wait on
  Counter sleepers_;  // workers asleep on posted_
  Counter left_;      // workers that joined and have left the job
  Counter caller_waiting_;
  Counter barrier_arrived_;
  Counter barrier_generation_;
  Counter barrier_sleepers_;
  std::atomic<std::chrono::steady_clock::rep> serial_until_{0};  // loops before this time run inline
  std::uint32_t epoch_ = 0;
  int started_ = 0;  // workers started
};

}  // namespace lumiflow
