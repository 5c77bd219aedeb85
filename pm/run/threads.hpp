// Threads that never make a run slower: the OpenMP thread count and the wait policy of idle
// threads.
//
// libgomp's default lets a thread that reaches a barrier spin for about 300 000 iterations
// before it sleeps. On a machine where other processes compete for the cores, a spinning
// thread burns the time slice its partner needs to finish the step, and a run on 2 threads
// was measured up to 15 times slower than on one, and past 10x again in the sweep of
// doc/benchmarks.md ("Threads on a busy machine"). In that sweep every bounded spin
// (GOMP_SPINCOUNT = 1000, 10000, 100000) still made some run slower on 2 threads than on 1;
// no spinning at all (kSpinCount = 0, which is libgomp's OMP_WAIT_POLICY=passive) never did,
// so that is the default. pm::ThreadTuner (thread_tuner.hpp) covers what a policy cannot.
// libgomp reads its environment once, when it is loaded, so the CLI sets the variable and
// re-executes itself once; the Python module sets it before it loads the engine.
#pragma once

namespace pm {

// Iterations a waiting thread spins before it sleeps (GOMP_SPINCOUNT), chosen by the loaded
// and unloaded sweep (doc/benchmarks.md): 0, i.e. waiting threads sleep at once (passive).
inline constexpr long kSpinCount = 0;

// Unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set, sets GOMP_SPINCOUNT = kSpinCount and
// re-executes the program (argv as given) so the OpenMP runtime reads it. Call first in
// main(). Does nothing if the user chose a policy, or after the re-execution; if the
// re-execution fails the program carries on with the runtime's default.
void apply_default_wait_policy(char** argv);

// Sets the OpenMP thread count; n <= 0 keeps the default (one per core).
void set_thread_count(int n);
int thread_count();

} // namespace pm
