#include "threads.hpp"

#include <cstdlib>
#include <omp.h>
#include <string>
#include <unistd.h>

namespace pm {

void apply_default_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") ||
      std::getenv("PMFRAG_WAIT_POLICY_APPLIED"))
    return;
  setenv("GOMP_SPINCOUNT", std::to_string(kSpinCount).c_str(), 1);
  setenv("PMFRAG_WAIT_POLICY_APPLIED", "1", 1);
  execv("/proc/self/exe", argv);
  // Only reached if execv failed: carry on with the runtime's default policy.
}

void set_thread_count(int n) {
  if (n > 0)
    omp_set_num_threads(n);
}

int thread_count() {
  return omp_get_max_threads();
}

} // namespace pm
