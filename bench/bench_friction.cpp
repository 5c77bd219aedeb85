// Cost of Coulomb friction on contacts (doc/benchmarks.md, "Contact friction").
//
//   bench_friction [--case FILE] [--until T] [--mu MU] [--reps N] [--threads LIST]
//
// Runs the case (default cases/drop_weight_hex.toml) without friction to t = T (default
// 2e-5 s: the plate is crushing the ore, many contacts active), then steps copies of that
// state, timed alone and alternating so that both see the same machine load:
//   off   the case as given (friction = 0: the frictionless contact path);
//   mu    the same state with [contacts] friction = MU (default 0.3) added to the case, its
//         shear history starting from 0 at that state.
// For each thread count: the median wall and process-CPU seconds per step over N
// repetitions (default 5) of 200 steps each, and mu / off (CPU time: the time the process
// ran, less sensitive to a loaded machine; with 2 threads it includes OpenMP's spin-waits).
// /proc/loadavg is printed before and after. The friction variant is set through the case text, so
// the program also builds against a tree without friction (it then times `off` only), which is how
// the frictionless path is compared with the code before friction existed.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "open/open_case.hpp"
#include "pm/errors.hpp"
#include "pm/run/run_plan.hpp"

namespace {

using bench::loadavg;
using bench::median;
using bench::now;

// CPU seconds of the whole process (all threads): on a loaded machine the time we were
// actually running, which the wall clock is not.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bench_friction: cannot read %s\n", path.c_str());
    std::exit(2);
  }
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct PerStep {
  double wall = 0, cpu = 0; // [s/step]
};

// Wall and CPU seconds per step of `steps` steps of a copy of sim.
PerStep time_steps(const pm::Simulation& sim, int steps) {
  pm::Simulation copy = sim;
  copy.step(); // warm
  const double t0 = now(), c0 = cpu_now();
  for (int s = 0; s < steps; ++s)
    copy.step();
  return {(now() - t0) / steps, (cpu_now() - c0) / steps};
}

} // namespace

int main(int argc, char** argv) {
  std::string file = std::string(PMFRAG_SOURCE_DIR) + "/cases/drop_weight_hex.toml";
  double until = 2e-5, mu = 0.3;
  int reps = 5, steps = 200;
  std::vector<int> threads = {1, 2};
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--case")
      file = value;
    else if (key == "--until")
      until = std::stod(value);
    else if (key == "--mu")
      mu = std::stod(value);
    else if (key == "--reps")
      reps = std::stoi(value);
    else if (key == "--threads") {
      threads.clear();
      std::stringstream s(value);
      for (std::string t; std::getline(s, t, ',');)
        threads.push_back(std::stoi(t));
    } else {
      std::fprintf(stderr, "bench_friction: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  const std::string text = read_text(file);
  std::printf("bench_friction: %s to t = %g s, mu = %g, %d reps of %d steps\nloadavg before: %s\n",
              file.c_str(), until, mu, reps, steps, loadavg().c_str());

  pm::RunPlan plan = pm::open_plan_text(text, file);
  pm::Simulation& sim = *plan.simulation;
  if (sim.contacts().settings().mode == pm::ContactMode::Off) {
    std::fprintf(stderr, "bench_friction: the case has no contacts\n");
    return 2;
  }
  while (sim.state().time < until)
    sim.step();

  // The same state under the friction variant of the case (same dt: the same case).
  std::optional<pm::Simulation> with_mu;
  const std::string header = "\n[contacts]"; // the table's line, not a mention in a comment
  const auto at = text.find(header);
  if (at != std::string::npos) {
    std::string t = text;
    t.insert(at + header.size(), "\nfriction = " + std::to_string(mu));
    try {
      pm::RunPlan fp = pm::open_plan_text(t, file);
      pm::Model model = fp.simulation->model();
      model.dt = sim.model().dt;
      with_mu.emplace(std::move(model), sim.state());
    } catch (const pm::Error& e) {
      std::printf("friction variant not available in this build: %s\n", e.what());
    }
  }
  std::printf("%zu particles, %zu listed contact pairs, %zu active, dt %.4g s\n",
              sim.state().particles.size(), sim.contacts().listed_pairs(),
              sim.contacts().active_pairs(), sim.model().dt);

  std::printf("%8s %14s %14s %8s %16s %16s %8s\n", "threads", "off [s/step]", "mu [s/step]",
              "mu/off", "off [cpu s/step]", "mu [cpu s/step]", "mu/off");
  for (int n : threads) {
    omp_set_num_threads(n);
    std::vector<double> off, on, off_cpu, on_cpu;
    for (int r = 0; r < reps; ++r) {
      const PerStep a = time_steps(sim, steps);
      off.push_back(a.wall);
      off_cpu.push_back(a.cpu);
      if (with_mu) {
        const PerStep b = time_steps(*with_mu, steps);
        on.push_back(b.wall);
        on_cpu.push_back(b.cpu);
      }
    }
    const double a = median(off), b = median(on), ac = median(off_cpu), bc = median(on_cpu);
    std::printf("%8d %14.4g %14.4g %8.3f %16.4g %16.4g %8.3f\n", n, a, b, with_mu ? b / a : 0.0, ac,
                bc, with_mu ? bc / ac : 0.0);
  }
  std::printf("loadavg after: %s\n", loadavg().c_str());
  return 0;
}
