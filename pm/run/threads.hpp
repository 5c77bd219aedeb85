// Threads that never make a run slower: the OpenMP thread count and the wait policy of idle
// threads.
//
// libgomp's default lets a thread that reaches a barrier spin for about 300 000 iterations
// before it sleeps. On a machine where another process competes for the cores, a spinning
// thread burns the time slice its partner needs to finish the step, and a run on 2 threads
// was measured up to 15 times slower than on one (doc/benchmarks.md). A bounded spin
// (kSpinCount iterations, then sleep) keeps the unloaded speed and removes the collapse.
// libgomp reads its environment once, when it is loaded, so the CLI sets the variables and
// re-executes itself once; the Python module sets them before it loads the engine.
#pragma once

namespace pm {

// Iterations a waiting thread spins before it sleeps (GOMP_SPINCOUNT), chosen by the loaded
// and unloaded bench (doc/benchmarks.md).
inline constexpr long kSpinCount = 10000;

// Unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set, sets GOMP_SPINCOUNT = kSpinCount and
// re-executes the program (argv as given) so the OpenMP runtime reads it. Call first in
// main(). Does nothing if the user chose a policy, or after the re-execution; if the
// re-execution fails the program carries on with the runtime's default.
void apply_default_wait_policy(char** argv);

// Sets the OpenMP thread count; n <= 0 keeps the default (one per core).
void set_thread_count(int n);
int thread_count();

} // namespace pm
