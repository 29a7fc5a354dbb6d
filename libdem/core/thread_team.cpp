#include "thermodem/core/thread_team.hpp"

#include <linux/futex.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <string>
#include <stdexcept>
#include <thread>
#include <vector>

namespace dem {
namespace {

using Word = std::atomic<std::uint32_t>;

// The spin-wait hint: PAUSE on x86-64, YIELD on aarch64, nothing elsewhere.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}
static_assert(sizeof(Word) == sizeof(std::uint32_t) && Word::is_always_lock_free, "a futex word is 32 bits");

void futex_wait(Word& w, std::uint32_t value) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&w), FUTEX_WAIT_PRIVATE, value, nullptr, nullptr, 0);
}
void futex_wake(Word& w, int count) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&w), FUTEX_WAKE_PRIVATE, count, nullptr, nullptr, 0);
}

// Returns once `w` no longer holds `value`: spins up to `budget` pauses (and updates it, see
// ThreadTeam::next_spin_limit), then sleeps on the futex (counted in `sleepers`, so that the
// writer wakes it only when someone sleeps). The writer changes `w`, then reads `sleepers`,
// both sequentially consistent, as this side increments `sleepers`, then reads `w`: one of the
// two sees the other. Members sharing a budget race on it harmlessly (it only sets how long
// they spin).
void wait_while(Word& w, std::uint32_t value, Word& sleepers, Word& budget) {
  const std::uint32_t limit = budget.load(std::memory_order_relaxed);
  for (std::uint32_t k = 0; k < limit; ++k) {
    if (w.load(std::memory_order_acquire) != value) {
      budget.store(ThreadTeam::next_spin_limit(limit, false, k), std::memory_order_relaxed);
      return;
    }
    cpu_relax();
  }
  budget.store(ThreadTeam::next_spin_limit(limit, true, limit), std::memory_order_relaxed);
  sleepers.fetch_add(1);
  while (w.load() == value) futex_wait(w, value);
  sleepers.fetch_sub(1);
}

// Changes nothing; wakes the sleepers of `w` after its writer changed it.
void wake(Word& w, Word& sleepers, int count) {
  if (sleepers.load() != 0) futex_wake(w, count);
}

// One worker's mailbox, on its own cache line.
struct alignas(64) Mailbox {
  Word go{0};        // set by member 0 to a new job's word (job_word) to start it, or to stop
  Word sleeping{0};  // the worker sleeps on `go`
};

// A job's word in the mailboxes: its ticket (31 bits, a new one per job) and its kind in the
// low bit (1: chunks, 0: a run, or the stop).
constexpr std::uint32_t job_word(std::uint32_t ticket, bool chunks) { return (ticket << 1) | (chunks ? 1u : 0u); }

// The chunk cursor: the job's ticket, the next chunk from the front and one past the next
// from the back (the chunks [front, back) are unclaimed).
constexpr std::uint64_t cursor_word(std::uint32_t ticket, std::uint64_t front, std::uint64_t back) {
  return (static_cast<std::uint64_t>(ticket) << 32) | (front << 16) | back;
}

}  // namespace

struct ThreadTeam::Impl {
  std::vector<std::thread> workers;                // worker k is member k + 1
  std::vector<std::unique_ptr<Mailbox>> mailboxes;
  std::uint32_t ticket = 0;                        // the last job's, 31 bits (member 0's alone)
  // The run under way (written by member 0 before it sets the mailboxes; a worker reads it
  // before it ends its part, which member 0 waits for).
  void (*call)(void*, int, int) = nullptr;
  void* body = nullptr;
  int nt = 0;
  std::atomic<bool> stop{false};
  bool running = false;
  alignas(64) Word pending{0};  // workers still in the run's body
  Word member0_sleeping{0};
  alignas(64) Word arrived{0};  // members at the barrier
  alignas(64) Word phase{0};    // bumped when the last member arrives
  Word phase_sleepers{0};
  // The chunk job under way: written by member 0 before it sets the cursor; a worker reads it
  // only once it has claimed a chunk, and the job does not end before that chunk is done.
  void (*chunk_call)(void*, std::size_t, int) = nullptr;
  void* chunk_body = nullptr;
  std::uint32_t chunk_count = 0;
  alignas(64) std::atomic<std::uint64_t> cursor{0};
  alignas(64) Word done{0};  // chunks done
  // The spin bounds of the three waits: for a job, for the workers (or their chunks), at the barrier.
  alignas(64) Word go_budget{kSpinLimit};
  alignas(64) Word pending_budget{kSpinLimit};
  alignas(64) Word phase_budget{kSpinLimit};

  ~Impl() {
    stop.store(true);
    const std::uint32_t word = job_word(next_ticket(), false);
    for (auto& m : mailboxes) {
      m->go.store(word);
      futex_wake(m->go, 1);
    }
    for (auto& w : workers) w.join();
  }

  // Worker k's loop. Its mailbox is handed to it, not looked up in `mailboxes`, which grow()
  // may reallocate while the worker runs.
  void work(std::size_t k, Mailbox& m) {
    const int member = static_cast<int>(k) + 1;
    std::uint32_t seen = 0;
    for (;;) {
      wait_while(m.go, seen, m.sleeping, go_budget);
      seen = m.go.load(std::memory_order_acquire);
      if (stop.load(std::memory_order_relaxed)) return;
      if (seen & 1u) {
        take_chunks(seen >> 1, member);
        continue;
      }
      call(body, member, nt);
      if (pending.fetch_sub(1) == 1) wake(pending, member0_sleeping, 1);
    }
  }

  // Claims and runs chunks of job `job` (member 0 from the front, the others from the back)
  // until none is left, or the job is over; returns how many it ran. A worker counts each chunk
  // done at once (member 0 may be waiting for it); member 0 counts its own in the caller.
  std::uint32_t take_chunks(std::uint32_t job, int member) {
    std::uint32_t ran = 0;
    for (;;) {
      std::uint64_t w = cursor.load(std::memory_order_acquire), next;
      std::uint64_t c;
      do {
        const std::uint64_t front = (w >> 16) & 0xffff, back = w & 0xffff;
        if (static_cast<std::uint32_t>(w >> 32) != job || front >= back) return ran;
        c = member == 0 ? front : back - 1;
        next = member == 0 ? cursor_word(job, front + 1, back) : cursor_word(job, front, back - 1);
      } while (!cursor.compare_exchange_weak(w, next, std::memory_order_acq_rel, std::memory_order_acquire));
      const std::uint32_t count = chunk_count;  // read while the job cannot end
      chunk_call(chunk_body, static_cast<std::size_t>(c), member);
      ++ran;
      if (member != 0 && done.fetch_add(1) + 1 == count) wake(done, member0_sleeping, 1);
    }
  }

  void grow(std::size_t workers_needed) {
    while (workers.size() < workers_needed) {
      const std::size_t k = workers.size();
      mailboxes.push_back(std::make_unique<Mailbox>());
      Mailbox* box = mailboxes.back().get();
      workers.emplace_back([this, k, box] { work(k, *box); });
      const std::string name = ("thermodem-" + std::to_string(k + 1)).substr(0, 15);  // 16 bytes with the NUL
      pthread_setname_np(workers.back().native_handle(), name.c_str());
    }
  }

  std::uint32_t next_ticket() { return ticket = (ticket + 1) & 0x7fffffffu; }

  // Sets workers 1 .. nt - 1's mailboxes to job `job`'s word, waking those that sleep.
  void start_job(int nt, std::uint32_t job, bool chunks) {
    const std::uint32_t word = job_word(job, chunks);
    for (int k = 0; k + 1 < nt; ++k) {
      Mailbox& m = *mailboxes[static_cast<std::size_t>(k)];
      m.go.store(word);
      wake(m.go, m.sleeping, 1);
    }
  }
};

ThreadTeam::ThreadTeam() : impl_(std::make_unique<Impl>()) {}
ThreadTeam::~ThreadTeam() = default;
ThreadTeam::ThreadTeam(const ThreadTeam&) : ThreadTeam() {}
ThreadTeam& ThreadTeam::operator=(const ThreadTeam&) { return *this; }
ThreadTeam::ThreadTeam(ThreadTeam&&) noexcept = default;
ThreadTeam& ThreadTeam::operator=(ThreadTeam&&) noexcept = default;

void ThreadTeam::run_erased(int nt, void (*call)(void*, int, int), void* body) {
  if (!impl_) impl_ = std::make_unique<Impl>();  // moved from
  Impl& s = *impl_;
  if (s.running) throw std::logic_error("ThreadTeam::run: a run inside a run");
  if (nt <= 1) {
    s.nt = 1;
    s.running = true;
    call(body, 0, 1);
    s.running = false;
    return;
  }
  s.grow(static_cast<std::size_t>(nt - 1));
  s.call = call;
  s.body = body;
  s.nt = nt;
  s.running = true;
  s.arrived.store(0);
  s.pending.store(static_cast<std::uint32_t>(nt - 1));
  s.start_job(nt, s.next_ticket(), false);
  call(body, 0, nt);
  for (;;) {
    const std::uint32_t left = s.pending.load(std::memory_order_acquire);
    if (left == 0) break;
    wait_while(s.pending, left, s.member0_sleeping, s.pending_budget);
  }
  s.running = false;
}

void ThreadTeam::chunks_erased(int nt, std::size_t chunks, void (*call)(void*, std::size_t, int), void* body) {
  if (!impl_) impl_ = std::make_unique<Impl>();  // moved from
  Impl& s = *impl_;
  if (s.running) throw std::logic_error("ThreadTeam::for_chunks: a job inside a job");
  if (chunks > kMaxChunks)
    throw std::logic_error("ThreadTeam::for_chunks: " + std::to_string(chunks) + " chunks, at most " +
                           std::to_string(kMaxChunks));
  s.running = true;
  s.nt = 1;  // no barrier inside chunks
  if (nt <= 1 || chunks <= 1) {
    for (std::size_t c = 0; c < chunks; ++c) call(body, c, 0);
    s.running = false;
    return;
  }
  s.grow(static_cast<std::size_t>(nt - 1));
  s.chunk_call = call;
  s.chunk_body = body;
  s.chunk_count = static_cast<std::uint32_t>(chunks);
  s.done.store(0, std::memory_order_relaxed);
  const std::uint32_t job = s.next_ticket();
  s.cursor.store(cursor_word(job, 0, chunks), std::memory_order_release);
  s.start_job(nt, job, true);
  const std::uint32_t mine = s.take_chunks(job, 0);
  const auto count = static_cast<std::uint32_t>(chunks);
  for (std::uint32_t now = s.done.fetch_add(mine) + mine; now != count; now = s.done.load(std::memory_order_acquire))
    wait_while(s.done, now, s.member0_sleeping, s.pending_budget);
  s.running = false;
}

void ThreadTeam::barrier() {
  Impl& s = *impl_;
  if (s.nt <= 1) return;
  const std::uint32_t phase = s.phase.load(std::memory_order_acquire);
  if (s.arrived.fetch_add(1) + 1 == static_cast<std::uint32_t>(s.nt)) {
    s.arrived.store(0);
    s.phase.fetch_add(1);
    wake(s.phase, s.phase_sleepers, INT_MAX);
  } else {
    wait_while(s.phase, phase, s.phase_sleepers, s.phase_budget);
  }
}

}  // namespace dem
