// Threads that never make a run slower: the OpenMP thread count and the wait policy of idle
// threads.
//
// libgomp's default lets a thread that reaches a barrier spin for about 300 000 iterations
// before it sleeps. On a machine where other processes compete for the cores, a spinning
// thread burns the time slice its partner needs to finish the step, and a run on 2 threads
// was measured up to 15 times slower than on one, and past 10x again in the sweep of
// doc/benchmarks.md ("Threads on a busy machine"). In that sweep every bounded spin
// (GOMP_SPINCOUNT = 1000, 10000, 100000) still made some run slower on 2 threads than on 1;
// no spinning at all (0, libgomp's OMP_WAIT_POLICY=passive) never did, but cost the
// unloaded speed-up at small N (2 threads 0.92x of 1 at N = 1e4). The runner's
// pm::ThreadTuner (thread_tuner.hpp) falls back to one thread when the machine is busy, so
// with it a bounded spin keeps both: measured on an idle machine (load 0.05, medians of 3,
// doc/benchmarks.md), spin 20000 + tuner gives 1.54x / 1.82x / 1.95x / 1.72x unloaded (hex
// 1e4 / 1e5 / 1e6, BCC 1e5) and 0.98x / 0.96x / 0.94x / 0.94x of one thread with one busy
// competitor; spin 0 + tuner gave 1.00x / 1.66x / 1.92x / 1.79x and 0.99x / 0.94x / 0.96x /
// 0.96x.
// libgomp reads its environment once, when it is loaded, so the CLI sets the variable and
// re-executes itself once; the Python module sets it before it loads the engine.
#pragma once

namespace pm {

// Iterations a waiting thread spins before it sleeps (GOMP_SPINCOUNT), chosen by the loaded
// and unloaded bench with the tuner on (doc/benchmarks.md): a few tens of microseconds.
inline constexpr long kSpinCount = 20000;

// Unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set, sets GOMP_SPINCOUNT = kSpinCount and
// re-executes the program (argv as given) so the OpenMP runtime reads it. Call first in
// main(). Does nothing if the user chose a policy, or after the re-execution; if the
// re-execution fails the program carries on with the runtime's default.
void apply_default_wait_policy(char** argv);

// Sets the OpenMP thread count; n <= 0 keeps the default (one per core).
void set_thread_count(int n);
int thread_count();

} // namespace pm
