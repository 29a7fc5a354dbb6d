// The engine's own team of threads for its parallel loops (DESIGN §5), instead of OpenMP's.
//
// Why not OpenMP's: libgomp's threads wait for work and at barriers by spinning, for about
// 300,000 spins by default (milliseconds), and that setting (OMP_WAIT_POLICY, GOMP_SPINCOUNT)
// is read once, when libgomp is initialised. On a machine whose other cores are busy, a
// spinning member takes the core its partner needs: a two-thread run with the other core busy
// took 16 times as long as one thread. The FMU is a library in someone else's process, so it
// cannot choose libgomp's settings. A member of this team spins for a bounded time, then
// sleeps on a futex until it is woken. The bound adapts at each kind of wait (the workers'
// wait for a run, member 0's wait for the workers, the barrier): a wait that had to sleep halves
// it, down to kSpinFloor pauses, since spinning lost (the partner was descheduled, or had long
// work left); a wait that a spin of k pauses ended raises it to 2 k + kSpinFloor if lower, up
// to kSpinLimit (about 30 to 60 microseconds). So on a busy machine a member whose partner is
// descheduled soon gives its core up at once, and on a quiet one the short waits stay spins.
//
// Two kinds of job: a run (every member runs the body once, with barriers inside if it likes) and
// a chunk job (for_chunks: the members claim chunks as they come, and the job ends when the
// chunks are done, whoever did them), which the engine's per-iteration loops use, so that a
// member the OS has descheduled between chunks costs nothing.
//
// Each engine owns one team (no globals: several engines, or FMU instances, step
// concurrently from different threads, each with its own team). The calling thread is member
// 0; workers start on the first run that needs them and end with the team. A copy of a team
// is a new team without workers (an engine stays copyable); a move takes the workers along.
#pragma once

#include <cstdint>
#include <memory>
#include <type_traits>

namespace dem {

// The most threads an engine takes (a scenario's `threads`, --threads, the FMU's and Python's).
inline constexpr int kMaxThreads = 4096;

class ThreadTeam {
 public:
  ThreadTeam();
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&);
  ThreadTeam& operator=(const ThreadTeam&);
  ThreadTeam(ThreadTeam&&) noexcept;
  ThreadTeam& operator=(ThreadTeam&&) noexcept;

  // Runs body(t, nt) for t = 0 .. nt - 1, member 0 on the calling thread, and returns when
  // every member has returned. `body` must not throw. nt <= 1 runs body(0, 1) on the caller
  // alone.
  template <class F>
  void run(int nt, F&& body) {
    auto call = [](void* f, int t, int n) { (*static_cast<std::remove_reference_t<F>*>(f))(t, n); };
    run_erased(nt, call, &body);
  }

  // Inside a run's body: returns when every member of the run has called it.
  void barrier();

  // Runs body(c, t) for each chunk c = 0 .. chunks - 1 (at most kMaxChunks) on up to nt members,
  // t < nt being the member that runs it (0: the calling thread), and returns when every chunk
  // is done. Members claim chunks as they come, member 0 ascending from the first, the workers
  // descending from the last: on a quiet machine each keeps to its end (its data stays in its
  // cache), and the chunks of a member the OS has descheduled go to the others. The return waits
  // for the chunks, not for the members: a worker that claimed none (it slept, or was not given
  // the core) is not waited for, so a busy core costs at most the chunk its member was inside.
  // `body` must not throw. nt <= 1 or chunks <= 1 runs every chunk on the caller, in order.
  template <class F>
  void for_chunks(int nt, std::size_t chunks, F&& body) {
    auto call = [](void* f, std::size_t c, int t) { (*static_cast<std::remove_reference_t<F>*>(f))(c, t); };
    chunks_erased(nt, chunks, call, &body);
  }
  static constexpr std::size_t kMaxChunks = 0xffff;

  // The most and the fewest pauses a waiting member spins before it sleeps.
  static constexpr std::uint32_t kSpinLimit = 2000;
  static constexpr std::uint32_t kSpinFloor = 32;
  // The spin bound after a wait under bound `limit` that a spin of `spins` pauses ended
  // (`slept` false) or that slept.
  static constexpr std::uint32_t next_spin_limit(std::uint32_t limit, bool slept, std::uint32_t spins) {
    if (slept) return limit / 2 > kSpinFloor ? limit / 2 : kSpinFloor;
    const std::uint32_t want = 2 * spins + kSpinFloor;
    return want <= limit ? limit : (want < kSpinLimit ? want : kSpinLimit);
  }

 private:
  struct Impl;
  void run_erased(int nt, void (*call)(void*, int, int), void* body);
  void chunks_erased(int nt, std::size_t chunks, void (*call)(void*, std::size_t, int), void* body);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dem
