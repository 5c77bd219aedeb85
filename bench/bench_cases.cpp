// Speed of the paper's fracturing runs (doc/benchmarks.md, "The paper's runs").
//
//   bench_cases [--reps N] [--cases DIR] [--out DIR] [--only TEXT]
//
// For each scenario (the drop-weight case with contacts off / paper / dynamic, the same
// case with every bond type set to (7,14) at its own k, and the 3-D compression block with
// paper and dynamic contacts), on 1 and 2 threads:
//   engine rate   particle-steps/s of Simulation::step() from t = 0 to the case's end time
//                 (the whole fracturing run: breaking, contacts, boundaries, the ledger's
//                 bookkeeping inside the step), with the runner's thread tuner (2 threads
//                 or 1, whichever steps faster on the machine as it is);
//   run rate      the same run through pm::run (probes, series rows, frames, break events
//                 written to HDF5): the difference is the run's own overhead;
//   shares        of the engine step, at the state of the run's middle step: the bond
//                 kernel (compute_bond_forces), the contacts (the step from that state
//                 minus the same step with contacts off: forces, list checks and the
//                 rebuilds at the rate that state needs them), the break detection
//                 (break_overstretched_bonds on a copy), and the rest (integration,
//                 boundaries, the ledger), each timed alone over repeated calls;
//   intact rate   the bond kernel on the intact lattice at t = 0 (particle-evaluations/s),
//                 mixed laws against the single-law variant of the same lattice.
// Medians over --reps repetitions (default 3); /proc/loadavg is printed before and after.
// --only TEXT runs only the scenarios whose name contains TEXT (e.g. "bcc", "paper").
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "open/open_case.hpp"
#include "pm/bond_forces.hpp"
#include "pm/fracture.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/runner.hpp"
#include "pm/run/thread_tuner.hpp"

namespace {

using bench::loadavg;
using bench::median;
using bench::now;

struct Scenario {
  std::string name;
  std::string file;
  std::function<void(pm::CaseFile&)> edit;
};

// Median seconds per call of fn over calls repeated for at least `min_s` seconds.
double time_per_call(const std::function<void()>& fn, double min_s = 0.2) {
  fn(); // warm
  std::vector<double> per;
  for (int rep = 0; rep < 3; ++rep) {
    long calls = 0;
    const double t0 = now();
    double t = t0;
    while (t - t0 < min_s / 3) {
      fn();
      ++calls;
      t = now();
    }
    per.push_back((t - t0) / double(calls));
  }
  return median(per);
}

struct Result {
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  std::string kernel;
  double engine = 0, run = 0;                                  // particle-steps/s
  double t_step = 0, t_bonds = 0, t_contacts = 0, t_break = 0; // s per call, mid-run state
  double intact = 0;            // bond kernel at t = 0, particle-evaluations/s
  double rebuilds_per_step = 0; // contact-list rebuilds per step at the mid-run state
};

Result measure(const Scenario& sc, int threads, int reps, const std::string& out_dir) {
  omp_set_num_threads(threads);
  pm::CaseFile cf = pm::open_case_file(sc.file);
  if (sc.edit)
    sc.edit(cf);
  Result r;
  std::vector<double> engine, run;
  for (int rep = 0; rep < reps; ++rep) {
    // Engine: the plain step loop over the whole run; the mid-run state is kept for shares.
    pm::RunPlan plan = pm::make_run_plan(cf);
    pm::Simulation& sim = *plan.simulation;
    r.particles = plan.counts.particles;
    r.steps = plan.steps;
    r.kernel = sim.kernel_name();
    if (rep == 0) {
      std::vector<std::uint8_t> over;
      pm::Particles p = sim.state().particles;
      r.intact = double(r.particles) / time_per_call([&] {
                   pm::compute_bond_forces(sim.state().slots, sim.model().classes, p, over);
                 });
    }
    double paused_s = 0; // time spent on the shares, taken out of the engine's wall time
    // As pm::run steps: N threads or one, whichever is faster on the machine as it is.
    pm::ThreadTuner tuner(threads);
    const double t0 = now();
    for (std::uint64_t s = 0; s < plan.steps; ++s) {
      tuner.before_step();
      sim.step();
      tuner.after_step();
      if (rep == 0 && s == plan.steps / 2) {
        // Shares at the run's middle: each part alone on copies of the state.
        const double paused = now();
        pm::Simulation copy = sim;
        const std::size_t rebuilds0 = copy.contacts().rebuilds();
        long stepped = 0;
        r.t_step = time_per_call([&] {
          copy.step();
          ++stepped;
        });
        r.rebuilds_per_step = double(copy.contacts().rebuilds() - rebuilds0) / double(stepped);
        pm::Particles p = sim.state().particles;
        std::vector<std::uint8_t> over;
        r.t_bonds = time_per_call(
            [&] { pm::compute_bond_forces(sim.state().slots, sim.model().classes, p, over); });
        if (sim.contacts().settings().mode != pm::ContactMode::Off) {
          // The same state stepped without contacts: the difference is what contacts cost
          // per step (forces, list checks and rebuilds at the rate this state needs them).
          pm::Model no_contacts = sim.model();
          no_contacts.contacts.mode = pm::ContactMode::Off;
          pm::Simulation bare(no_contacts, sim.state());
          r.t_contacts = std::max(0.0, r.t_step - time_per_call([&] { bare.step(); }));
        }
        pm::compute_bond_forces(sim.state().slots, sim.model().classes, p, over);
        r.t_break = time_per_call([&] {
          pm::BondSlots slots = sim.state().slots;
          std::vector<pm::BreakEvent> ev;
          pm::break_overstretched_bonds(slots, sim.model().classes, p, over, 0.0, 0, ev);
        });
        // The copy of the slots is inside the timed call: subtract its cost.
        const double t_copy = time_per_call([&] {
          pm::BondSlots slots = sim.state().slots;
          (void)slots;
        });
        r.t_break = std::max(0.0, r.t_break - t_copy);
        paused_s = now() - paused;
      }
    }
    const double wall = now() - t0 - paused_s;
    engine.push_back(double(r.particles) * double(plan.steps) / wall);
    // The same run through the runner, writing its output.
    pm::RunPlan plan2 = pm::make_run_plan(cf);
    pm::RunOptions o;
    o.out_dir = out_dir;
    o.progress = false;
    o.overwrite = true;
    std::ostringstream log;
    const double t1 = now();
    pm::run(plan2, o, log);
    run.push_back(double(r.particles) * double(plan2.steps) / (now() - t1));
  }
  r.engine = median(engine);
  r.run = median(run);
  return r;
}

void set_all_bonds(pm::CaseFile& cf, int p, int q) {
  for (pm::BondTypeSpec& b : cf.model.bond_types) {
    b.nearest.p = p;
    b.nearest.q = q;
    b.nearest.G.reset(); // k stays: the same stiffness at rest, another law
  }
}

void set_contacts(pm::CaseFile& cf, pm::ContactMode mode) {
  cf.model.contacts.mode = mode;
}

} // namespace

int main(int argc, char** argv) {
  int reps = 3;
  std::string cases = std::string(PMFRAG_SOURCE_DIR) + "/cases";
  std::string out = std::filesystem::temp_directory_path() / "pmfrag_bench_cases";
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--reps")
      reps = std::max(1, std::stoi(argv[i + 1]));
    else if (a == "--cases")
      cases = argv[i + 1];
    else if (a == "--out")
      out = argv[i + 1];
    else if (a == "--only")
      only = argv[i + 1];
  }
  std::filesystem::create_directories(out);
  const std::string dw = cases + "/drop_weight_hex.toml", bcc = cases + "/bcc_compression_3d.toml";
  const std::vector<Scenario> scenarios = {
      {"drop_weight_hex, contacts off", dw,
       [](pm::CaseFile& c) { set_contacts(c, pm::ContactMode::Off); }},
      {"drop_weight_hex, paper contacts", dw, nullptr},
      {"drop_weight_hex, dynamic contacts", dw,
       [](pm::CaseFile& c) { set_contacts(c, pm::ContactMode::Dynamic); }},
      {"drop_weight_hex, all (7,14), contacts off", dw,
       [](pm::CaseFile& c) {
         set_all_bonds(c, 7, 14);
         set_contacts(c, pm::ContactMode::Off);
       }},
      {"drop_weight_hex, all (7,14), paper contacts", dw,
       [](pm::CaseFile& c) { set_all_bonds(c, 7, 14); }},
      {"bcc_compression_3d, paper contacts", bcc,
       [](pm::CaseFile& c) {
         set_contacts(c, pm::ContactMode::Paper);
         c.model.contacts.candidate_radius = 10 * c.model.specimen.r0;
       }},
      {"bcc_compression_3d, dynamic contacts", bcc, nullptr},
  };
  std::printf("# bench_cases: medians of %d repetitions; /proc/loadavg before: %s\n", reps,
              loadavg().c_str());
  std::printf(
      "| scenario | threads | particles | steps | kernel | engine [p-steps/s] | run [p-steps/s] | "
      "overhead | bonds | contacts | breaking | rest | rebuilds/100 steps | intact kernel [p/s] "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Scenario& sc : scenarios)
    for (int threads : {1, 2}) {
      if (sc.name.find(only) == std::string::npos)
        continue;
      const Result r = measure(sc, threads, reps, out);
      const double rest = std::max(0.0, r.t_step - r.t_bonds - r.t_contacts - r.t_break);
      auto pct = [&](double t) { return r.t_step > 0 ? 100.0 * t / r.t_step : 0.0; };
      std::printf("| %s | %d | %zu | %llu | %s | %.3g | %.3g | %.0f %% | %.0f %% | %.0f %% | %.0f "
                  "%% | %.0f %% | %.1f | %.3g |\n",
                  sc.name.c_str(), threads, r.particles, (unsigned long long)r.steps,
                  r.kernel.c_str(), r.engine, r.run, 100.0 * (1.0 - r.run / r.engine),
                  pct(r.t_bonds), pct(r.t_contacts), pct(r.t_break), pct(rest),
                  100 * r.rebuilds_per_step, r.intact);
      std::fflush(stdout);
    }
  std::printf("# /proc/loadavg after: %s\n", loadavg().c_str());
  return 0;
}
