#include "thread_tuner.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <omp.h>

namespace pm {

ThreadTuner::ThreadTuner(int max_threads, ThreadTunerSettings settings)
    : s_(settings), max_(max_threads > 0 ? max_threads : 1) {
  const char* env = std::getenv("PMFRAG_TUNE_THREADS");
  enabled_ = max_ > 1 && !(env && std::strcmp(env, "0") == 0);
  current_ = max_;
  start(Phase::TrialMax, max_);
}

ThreadTuner::~ThreadTuner() {
  if (applied_ != 0 && applied_ != max_)
    omp_set_num_threads(max_);
}

void ThreadTuner::start(Phase phase, int threads) {
  phase_ = phase;
  if (threads != current_)
    skip_next_ = true;
  current_ = threads;
  elapsed_ = 0;
  steps_ = 0;
}

void ThreadTuner::before_step() {
  if (!enabled_)
    return;
  if (applied_ != current_) {
    omp_set_num_threads(current_);
    applied_ = current_;
    skip_next_ = true;
  }
  t0_ = Clock::now();
}

void ThreadTuner::after_step() {
  if (!enabled_)
    return;
  const double dt = std::chrono::duration<double>(Clock::now() - t0_).count();
  if (skip_next_) {
    skip_next_ = false;
    return;
  }
  elapsed_ += dt;
  ++steps_;
  switch (phase_) {
  case Phase::TrialMax:
    if (elapsed_ >= s_.window && steps_ >= std::uint64_t(s_.min_window_steps)) {
      per_step_max_ = elapsed_ / double(steps_);
      start(Phase::TrialOne, 1);
    }
    break;
  case Phase::TrialOne:
    if (elapsed_ >= s_.window && steps_ >= std::uint64_t(s_.min_window_steps)) {
      per_step_one_ = elapsed_ / double(steps_);
      ++checks_;
      const bool one = per_step_one_ * (1.0 + s_.keep_margin) < per_step_max_;
      chose_one_ += one;
      start(Phase::Keep, one ? 1 : max_);
    }
    break;
  case Phase::Keep:
    if (elapsed_ >= s_.period)
      start(Phase::TrialMax, max_);
    break;
  }
}

std::string ThreadTuner::summary() const {
  char buf[256];
  if (!enabled_) {
    std::snprintf(buf, sizeof buf, "%d thread%s", max_, max_ == 1 ? "" : "s");
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "%d threads, tuned: 1 thread chosen in %llu of %llu checks (last: %d threads "
                "%.3g s/step, 1 thread %.3g s/step)",
                max_, (unsigned long long)chose_one_, (unsigned long long)checks_, max_,
                per_step_max_, per_step_one_);
  return buf;
}

} // namespace pm
