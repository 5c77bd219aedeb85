// An adaptive thread count for a run: results are bitwise identical for every thread count
// (tests/pm/test_dynamics.cpp), so a run may pick, and keep re-picking, whichever of its
// N threads or one thread steps faster on the machine as it is now.
//
// Why: a step is short (65 us at N = 1e4, a few ms at 1e6) and has barriers, so a thread
// that is descheduled by another process stalls its partners at every barrier. With one
// competing busy process on this 2-core VM, 2 threads ran up to 15x slower than one
// (doc/benchmarks.md); no OpenMP wait policy removes that when the machine is oversubscribed.
//
// How: alternately time a short window of steps on N threads and on 1 thread (the first step
// after a change is not counted), keep the faster for a longer stretch, then measure again.
// Only the time inside step() counts (before_step() to after_step()), so output written
// between steps does not bias the choice. With N = 1 the tuner does nothing.
//
//   pm::ThreadTuner tuner(pm::thread_count());
//   while (...) {
//     tuner.before_step();
//     sim.step();
//     tuner.after_step();
//   }
//   log << tuner.summary();
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace pm {

struct ThreadTunerSettings {
  double window = 0.05;      // [s] of step time measured per thread count, per trial
  int min_window_steps = 3;  // and at least this many steps (after the discarded first)
  double period = 2.0;       // [s] of step time the choice is kept before measuring again
  double keep_margin = 0.05; // one thread is chosen only if >= 5 % faster than N
};

class ThreadTuner {
public:
  // max_threads: the thread count of the run (--threads, or one per core). Tuning is off if
  // max_threads <= 1 or if the environment sets PMFRAG_TUNE_THREADS=0.
  explicit ThreadTuner(int max_threads, ThreadTunerSettings settings = {});
  // Restores the OpenMP thread count to max_threads if the tuner changed it, so a later run
  // in the same process (Python module, tests) starts from the count it asked for.
  ~ThreadTuner();
  ThreadTuner(const ThreadTuner&) = delete;
  ThreadTuner& operator=(const ThreadTuner&) = delete;

  // Sets the OpenMP thread count for the coming step (omp_set_num_threads, only on change).
  void before_step();
  // Books the step's duration; ends a trial window or the kept stretch when it is due.
  void after_step();

  bool enabled() const { return enabled_; }
  int threads() const { return current_; } // threads of the coming / last step
  // e.g. "2 threads, tuned: 1 thread chosen in 3 of 4 checks (last: 2 threads 4.1e-4 s/step,
  // 1 thread 3.0e-4 s/step)"; "2 threads" if tuning is off.
  std::string summary() const;

private:
  enum class Phase { TrialMax, TrialOne, Keep };
  using Clock = std::chrono::steady_clock;

  void start(Phase phase, int threads);

  ThreadTunerSettings s_;
  int max_ = 1;
  bool enabled_ = false;
  Phase phase_ = Phase::TrialMax;
  int current_ = 1;
  int applied_ = 0;         // thread count last passed to omp_set_num_threads (0: none)
  bool skip_next_ = false;  // the first step after a change is not counted
  double elapsed_ = 0;      // [s] counted step time in the current phase
  std::uint64_t steps_ = 0; // counted steps in the current phase
  double per_step_max_ = 0; // [s/step] last trial on max_ threads
  double per_step_one_ = 0; // [s/step] last trial on 1 thread
  std::uint64_t checks_ = 0, chose_one_ = 0;
  Clock::time_point t0_;
};

} // namespace pm
