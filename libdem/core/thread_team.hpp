// The engine's own team of threads for its parallel loops (DESIGN §5), instead of OpenMP's.
//
// Why not OpenMP's: libgomp's threads wait for work and at barriers by spinning, for about
// 300,000 spins by default (milliseconds), and that setting (OMP_WAIT_POLICY, GOMP_SPINCOUNT)
// is read once, when libgomp is initialised. On a machine whose other cores are busy, a
// spinning member takes the core its partner needs: a two-thread run with the other core busy
// took 16 times as long as one thread. The FMU is a library in someone else's process, so it
// cannot choose libgomp's settings. A member of this team spins for a bounded time (about
// kSpinLimit pauses, tens of microseconds), then sleeps on a futex until it is woken.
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

  // Pauses a waiting member spins before it sleeps (about 30 to 60 microseconds).
  static constexpr std::uint32_t kSpinLimit = 2000;

 private:
  struct Impl;
  void run_erased(int nt, void (*call)(void*, int, int), void* body);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dem
