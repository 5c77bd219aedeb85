// Throughput of the real Simulation::step() on intact lattices with thermal motion: 2-D hex
// at N ~ 1e4, 1e5, 1e6 and 3-D BCC at N ~ 1e5, with 1 and 2 OpenMP threads.
//
// Physics as the LAMMPS peers (shared/bench/peers/README.md): (7,14) law, k = 8.660254e7 N/m,
// r0 = 2 mm, rho = 2700 kg/m^3, plate thickness t = r0, v_rms = 1 m/s (zero net momentum),
// dt = 0.05 * 2 pi / omega with omega = sqrt(k/m). Bonds break at peak force, as in
// production runs, but the thermal motion is far too small to break any (checked).
// The peers are periodic; these specimens have free edges (same N, same interior).
//
// The simulation is built through pm::make_run_plan from a CaseFile assembled here (explicit
// dt), as the CLI runner and the golden test build theirs: dt, its bound and the contact
// stiffness are decided in one place.
//
// --loaded adds the "loaded" scenario: each timing is repeated with one competing busy
// process (a child forked by this program that spins, ended by its pid), interleaved with
// the unloaded timing, so both see the same background. The competitor's CPU share and
// /proc/loadavg before and after are printed. The OpenMP wait policy is pmfrag's default
// (pm::apply_default_wait_policy) unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set.
//
// --laws L1,L2,...: the same lattice with several law layouts (bond kernel "fixed" against
// "mixed", doc/benchmarks.md "Mixed force laws"), every bond at the same k:
//   single   every bond (7,14) (the default, the only layout without --laws);
//   regions  the drop-weight case's three laws laid out like its specimen: "plate" (7,14)
//            in the bottom and top 15 % of the height (z in 3-D), "ore" (3,5) between, (2,10)
//            across the two interfaces;
//   composite four laws: three equal bands (7,14), (3,5), (5,10) with (2,10) interfaces;
//   checker  the drop-weight laws in alternating columns one site wide (x stripes of r0 in
//            hex, of the cubic cell a in BCC): the worst case, every 8-particle chunk mixes.
// Each layout is timed interleaved with the others (same background) and, besides the
// step, its bond kernel alone (pm::compute_bond_forces on the thermal state, particle-
// evaluations/s); the table gives both as ratios to "single" at the same thread count.
//
// Usage: bench_lattice [--reps R] [--seconds S] [--cases hex1e4,hex1e5,hex1e6,bcc1e5]
//                      [--threads 1,2,2t] [--loaded] [--jitter F] [--weights]
//                      [--laws single,regions,composite,checker]
// "2t" is 2 threads with the runner's adaptive thread count (pm::ThreadTuner, fresh for each
// timing, as in a new run): what `pmfrag run` does by default.
// Prints a table and one "RESULT key=value ..." line per (case, layout, threads, load).
#include <omp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "pm/bond_forces.hpp"
#include "pm/case/case_file.hpp"
#include "pm/lattice.hpp"
#include "pm/model_builder.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/thread_tuner.hpp"
#include "pm/run/threads.hpp"
#include "pm/shapes.hpp"
#include "pm/simulation.hpp"

namespace {

constexpr double kR0 = 0.002;     // [m]
constexpr double kK = 8.660254e7; // [N/m]
constexpr double kRho = 2700;     // [kg/m^3]
constexpr double kVrms = 1.0;     // rms speed [m/s]: v_rms / sqrt(dim) per component, as LAMMPS's
                                  // "velocity create" at T = m v_rms^2 / (2 kB) in 2-D
constexpr unsigned kSeed = 20240611; // velocity seed (recorded in the RESULT lines)

struct Case {
  std::string name;    // hex1e4, ...
  std::string lattice; // hex2d | bcc3d
  double n_target;
};

pm::BondTypeSpec bond_type(bool bcc, const std::string& a = "rock", const std::string& b2 = "rock",
                           int p = 7, int q = 14) {
  pm::BondTypeSpec b;
  b.name = a + "-" + b2;
  b.phase_a = a;
  b.phase_b = b2;
  b.nearest.p = p;
  b.nearest.q = q;
  b.nearest.k = kK;
  if (bcc)
    b.next = pm::ShellLawSpec{p, q, 0.5 * kK, std::nullopt};
  b.rule = pm::BreakRule::PeakForce;
  return b;
}

// The --laws layouts (see the header): phases, their bond types and where they sit. The
// specimen spans [0, ext[0]] x [0, ext[1]] (x [0, ext[2]]); `cell` is the column width of
// "checker" (r0 in hex, a in BCC), whose stripes [(u - 1/4) cell, (u + 3/4) cell) hold the
// sites at x = u cell and u cell + cell/2.
void apply_layout(pm::ModelSpec& s, const std::string& layout, const double ext[3], double cell) {
  if (layout == "single")
    return;
  const bool bcc = s.specimen.lattice == pm::LatticeKind::Bcc3D;
  const int dim = bcc ? 3 : 2, up = dim - 1; // the axis of the bands: y in 2-D, z in 3-D
  auto band = [&](double lo, double hi) {
    pm::Vec3 a{-1, -1, -1}, b{1e3, 1e3, 1e3};
    a[up] = lo;
    b[up] = hi;
    return pm::make_box(dim, a, b);
  };
  const double H = ext[up];
  s.phases = {{"plate", kRho}, {"ore", kRho}};
  s.specimen.base_phase = "ore";
  s.specimen.inclusions.clear();
  s.bond_types = {bond_type(bcc, "plate", "plate", 7, 14), bond_type(bcc, "ore", "ore", 3, 5),
                  bond_type(bcc, "plate", "ore", 2, 10)};
  if (layout == "regions") {
    s.specimen.inclusions = {{band(-1, 0.15 * H), "plate"}, {band(0.85 * H, H + 1), "plate"}};
  } else if (layout == "composite") {
    s.phases.push_back({"third", kRho});
    s.bond_types.push_back(bond_type(bcc, "third", "third", 5, 10));
    s.bond_types.push_back(bond_type(bcc, "plate", "third", 2, 10));
    s.bond_types.push_back(bond_type(bcc, "ore", "third", 2, 10));
    s.specimen.inclusions = {{band(-1, H / 3), "plate"}, {band(2 * H / 3, H + 1), "third"}};
  } else if (layout == "checker") {
    for (long u = 1; (double(u) - 0.25) * cell < ext[0] + cell; u += 2)
      s.specimen.inclusions.push_back({pm::make_box(dim, {(double(u) - 0.25) * cell, -1, -1},
                                                    {(double(u) + 0.75) * cell, 1e3, 1e3}),
                                       "plate"});
  } else {
    std::fprintf(stderr, "unknown law layout %s (single, regions, composite, checker)\n",
                 layout.c_str());
    std::exit(2);
  }
}

// Hex: C columns x R rows with C r0 ~ R (sqrt(3)/2) r0 and C R ~ N. Box width (C - 1/2) r0
// holds C sites in even and odd rows alike; this reproduces the peers' N exactly
// (10044, 99960, 999894). BCC: a cube of m^3 cells, 2 m^3 sites.
pm::ModelSpec make_spec(const Case& c, const std::string& layout) {
  pm::ModelSpec s;
  s.specimen.r0 = kR0;
  s.specimen.base_phase = "rock";
  s.phases = {{"rock", kRho}};
  if (c.lattice == "hex2d") {
    const double h = std::sqrt(3.0) / 2.0 * kR0;
    const long cols = std::lround(std::sqrt(c.n_target * h / kR0));
    const long rows = std::lround(c.n_target / double(cols));
    s.specimen.lattice = pm::LatticeKind::Hex2D;
    s.specimen.thickness = kR0;
    s.specimen.shape =
        pm::make_box(2, {0, 0, 0}, {(double(cols) - 0.5) * kR0, (double(rows) - 0.75) * h, 0});
    s.bond_types = {bond_type(false)};
    const double ext[3] = {(double(cols) - 0.5) * kR0, (double(rows) - 0.75) * h, 0};
    apply_layout(s, layout, ext, kR0);
  } else {
    const double a = 2.0 * kR0 / std::sqrt(3.0);
    const long m = std::lround(std::cbrt(c.n_target / 2.0));
    const double edge = (double(m) - 0.5) * a;
    s.specimen.lattice = pm::LatticeKind::Bcc3D;
    s.specimen.shape = pm::make_box(3, {0, 0, 0}, {edge, edge, edge});
    s.bond_types = {bond_type(true)};
    const double ext[3] = {edge, edge, edge};
    apply_layout(s, layout, ext, a);
  }
  return s;
}

// The case as the runner sees it: the spec above, dt = 0.05 * 2 pi / omega given explicitly,
// checked against the bound for bonds at their rest length (max_compression = 0), as before.
// The mass is the builder's (density * site measure * thickness), so dt is bit-for-bit the
// one the bench used when it set model.dt itself.
// --jitter F: sites perturbed by F r0 ([heterogeneity] site_jitter), which times the bond
// kernel's per-bond rest-length path; 0 (default): the regular lattice.
double g_jitter = 0.0;
// --weights: every bond gets a stiffness weight w in [0.5, 2] (BondSlots::stiffness_scale) and
// every particle a mass factor in [0.5, 2] (Model::mass_scale), seeded: the random networks'
// path (with --jitter: rest scales too). dt stays the regular lattice's (0.05 of the period,
// far inside the bound at w <= 2).
bool g_weights = false;

// Rebuilds the plan's simulation with random weights and masses (--weights).
void add_weights(std::unique_ptr<pm::Simulation>& sim) {
  pm::Model m = sim->model();
  pm::State s = sim->state();
  std::mt19937_64 g(kSeed ^ 0x5717);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  const std::size_t n = s.particles.size();
  pm::BondSlots& sl = s.slots;
  sl.stiffness_scale.assign(sl.neighbour.size(), 1.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < sl.stride; ++k) {
      const std::size_t a = sl.slot(i, k);
      if (sl.intact(a) && sl.neighbour[a] > i)
        sl.stiffness_scale[a] = sl.stiffness_scale[sl.partner_slot(i, sl.neighbour[a])] = u(g);
    }
  m.mass_scale.resize(n);
  for (double& x : m.mass_scale)
    x = u(g);
  sim = std::make_unique<pm::Simulation>(std::move(m), std::move(s));
}

pm::CaseFile make_case(const Case& c, const std::string& layout) {
  pm::CaseFile cf;
  cf.name = "bench_" + c.name;
  cf.path = "bench_lattice:" + c.name + ":" + layout;
  cf.model = make_spec(c, layout);
  cf.model.site_jitter = {g_jitter, kSeed};
  const double t = c.lattice == "hex2d" ? kR0 : 1.0;
  const double m = kRho * (pm::site_measure(cf.model.specimen.lattice, kR0) * t);
  cf.time_step.dt = 0.05 * 2.0 * M_PI / std::sqrt(kK / m);
  cf.time_step.max_compression = 0.0;
  cf.end_time = 1.0; // only bounds the plan's step count; the bench calls step() itself
  cf.output.frame_interval = cf.end_time;
  cf.output.series_interval = cf.end_time;
  return cf;
}

void thermal_velocities(pm::State& s) {
  std::mt19937_64 rng(kSeed);
  auto& p = s.particles;
  std::normal_distribution<double> g(0.0, kVrms / std::sqrt(double(p.dim)));
  for (int d = 0; d < p.dim; ++d) {
    double mean = 0;
    for (auto& v : p.v[d])
      mean += (v = g(rng));
    mean /= double(p.size());
    for (auto& v : p.v[d])
      v -= mean; // zero net momentum (equal masses)
  }
}

template <class T> std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// Memory held per particle by the State and the Model's per-particle data [B].
struct Footprint {
  std::size_t x = 0, v = 0, f = 0, tags = 0, neighbour = 0, bond_class = 0, initial = 0, groups = 0;
  std::size_t total() const { return x + v + f + tags + neighbour + bond_class + initial + groups; }
};
Footprint footprint(const pm::Simulation& sim) {
  const pm::State& s = sim.state();
  Footprint b;
  for (int d = 0; d < 3; ++d) {
    b.x += bytes(s.particles.x[d]);
    b.v += bytes(s.particles.v[d]);
    b.f += bytes(s.particles.f[d]);
  }
  b.tags = bytes(s.particles.phase) + bytes(s.particles.motion);
  b.neighbour = bytes(s.slots.neighbour);
  b.bond_class = bytes(s.slots.bond_class);
  b.initial = bytes(s.slots.initial_count);
  for (const pm::Group& grp : sim.model().groups)
    b.groups += bytes(grp.particles);
  return b;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Busy CPU time of the whole machine [s], from /proc/stat (user + nice + system + irq +
// softirq + steal), and of this process (all threads) [s].
double machine_busy_seconds() {
  std::FILE* fp = std::fopen("/proc/stat", "r");
  if (!fp)
    return 0.0;
  unsigned long long u = 0, ni = 0, sy = 0, id = 0, io = 0, irq = 0, sirq = 0, st = 0;
  const int got = std::fscanf(fp, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &u, &ni, &sy, &id,
                              &io, &irq, &sirq, &st);
  std::fclose(fp);
  if (got != 8)
    return 0.0;
  return double(u + ni + sy + irq + sirq + st) / double(sysconf(_SC_CLK_TCK));
}
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::string loadavg() {
  std::FILE* fp = std::fopen("/proc/loadavg", "r");
  char buf[128] = "?";
  if (fp) {
    if (!std::fgets(buf, sizeof buf, fp))
      buf[0] = 0;
    std::fclose(fp);
  }
  std::string s = buf;
  while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
    s.pop_back();
  return s;
}

// The "loaded" scenario's competitor: a forked child that spins until it is killed by its
// pid. The child only loops (nothing else is safe after fork in a threaded program).
struct Competitor {
  pid_t pid = -1;
  std::chrono::steady_clock::time_point started;
};
Competitor start_competitor() {
  Competitor c;
  std::fflush(nullptr);
  c.pid = fork();
  if (c.pid == 0) {
    volatile unsigned long spin = 0;
    for (;;)
      spin = spin + 1;
  }
  if (c.pid < 0) {
    std::perror("bench_lattice: fork");
    std::exit(1);
  }
  c.started = std::chrono::steady_clock::now();
  usleep(50000); // let the scheduler place it before the timing starts
  return c;
}
// Ends the competitor by its pid; returns the share of one core it got over its life [%].
double stop_competitor(const Competitor& c) {
  kill(c.pid, SIGKILL);
  int status = 0;
  rusage ru{};
  wait4(c.pid, &status, 0, &ru);
  const double life =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - c.started).count();
  const double cpu = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return life > 0 ? 100.0 * cpu / life : 0.0;
}

struct Timing {
  double wall = 0;   // [s]
  double cpu = 0;    // CPU time of this process (all threads, spinning included) [s]
  double bg_pct = 0; // CPU used by other processes during the run, % of all cores
};

// threads < 0: -threads with a fresh ThreadTuner; else that many threads.
Timing run_steps(pm::Simulation& sim, long steps, int threads) {
  pm::ThreadTuner tuner(threads < 0 ? -threads : 1);
  if (threads > 0)
    omp_set_num_threads(threads);
  const double busy0 = machine_busy_seconds(), cpu0 = process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  if (threads < 0)
    for (long s = 0; s < steps; ++s) {
      tuner.before_step();
      sim.step();
      tuner.after_step();
    }
  else
    for (long s = 0; s < steps; ++s)
      sim.step();
  const auto t1 = std::chrono::steady_clock::now();
  const double busy1 = machine_busy_seconds(), cpu1 = process_cpu_seconds();
  Timing t;
  t.wall = std::chrono::duration<double>(t1 - t0).count();
  t.cpu = cpu1 - cpu0;
  const double ncpu = double(sysconf(_SC_NPROCESSORS_ONLN));
  t.bg_pct = std::max(0.0, 100.0 * ((busy1 - busy0) - (cpu1 - cpu0)) / (t.wall * ncpu));
  return t;
}

using bench::split;

struct Row {
  std::string name;
  std::string layout; // --laws
  std::string kernel; // Simulation::kernel_name
  double kernel_rate; // bond kernel alone, median particle-evaluations/s
  double kernel_cpu;  // the same per CPU-second of our threads x threads (robust to load)
  std::size_t n;
  int threads;
  bool loaded;
  long steps;
  int reps;
  double med, lo, hi;
  double bpp;
  double bg_max;         // max over the repetitions of the background CPU % (noise flag)
  double cpu_rate;       // median particle-steps per CPU-second per thread x threads
  double competitor_pct; // median share of one core the competitor got (loaded only)
};

std::string threads_label(int threads) {
  return threads < 0 ? std::to_string(-threads) + "t" : std::to_string(threads);
}

const char* env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

} // namespace

int main(int argc, char** argv) {
  pm::apply_default_wait_policy(argv); // pmfrag's default, unless the user chose a policy
  int reps = 5;
  bool with_load = false;
  double seconds = 1.0;
  std::vector<std::string> case_names = {"hex1e4", "hex1e5", "hex1e6", "bcc1e5"};
  std::vector<int> thread_counts = {1, 2}; // -2: "2t"
  std::vector<std::string> layouts = {"single"};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--reps")
      reps = std::stoi(next());
    else if (arg == "--seconds")
      seconds = std::stod(next());
    else if (arg == "--cases")
      case_names = split(next());
    else if (arg == "--threads") {
      thread_counts.clear();
      for (const auto& t : split(next()))
        thread_counts.push_back(t.back() == 't' ? -std::stoi(t) : std::stoi(t));
    } else if (arg == "--loaded")
      with_load = true;
    else if (arg == "--jitter")
      g_jitter = std::stod(next());
    else if (arg == "--weights")
      g_weights = true;
    else if (arg == "--laws")
      layouts = split(next());
    else {
      std::fprintf(stderr,
                   "usage: %s [--reps R] [--seconds S] [--cases hex1e4,hex1e5,hex1e6,bcc1e5] "
                   "[--threads 1,2,2t] [--loaded] [--jitter F] [--weights] "
                   "[--laws single,regions,composite,checker]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::vector<Case> all = {{"hex1e4", "hex2d", 1e4},
                                 {"hex1e5", "hex2d", 1e5},
                                 {"hex1e6", "hex2d", 1e6},
                                 {"bcc1e5", "bcc3d", 1e5}};

  std::printf("# wait policy: OMP_WAIT_POLICY=%s GOMP_SPINCOUNT=%s (pmfrag default: "
              "GOMP_SPINCOUNT=%ld unless either is set); OMP_PROC_BIND=%s OMP_PLACES=%s; "
              "%d cores\n",
              env_or("OMP_WAIT_POLICY", "unset"), env_or("GOMP_SPINCOUNT", "unset"), pm::kSpinCount,
              env_or("OMP_PROC_BIND", "unset"), env_or("OMP_PLACES", "unset"),
              int(sysconf(_SC_NPROCESSORS_ONLN)));
  std::printf("# scenarios: unloaded%s\n",
              with_load ? ", loaded (one competing busy process forked by the bench, one per "
                          "timing, ended by its pid)"
                        : "");
  const std::string load_before = loadavg();
  std::printf("# /proc/loadavg before: %s\n", load_before.c_str());
  std::printf("# site jitter %g r0, bond weights and particle masses %s\n", g_jitter,
              g_weights ? "random in [0.5, 2] (--weights)" : "off");
  std::vector<bool> scenarios = {false};
  if (with_load)
    scenarios.push_back(true);

  std::vector<Row> rows;
  int failures = 0;
  for (const std::string& want : case_names) {
    auto it = std::find_if(all.begin(), all.end(), [&](const Case& c) { return c.name == want; });
    if (it == all.end()) {
      std::fprintf(stderr, "unknown case %s\n", want.c_str());
      return 2;
    }
    const Case& c = *it;
    // One simulation per law layout, all timed in the same repetitions.
    struct Layout {
      std::string name;
      pm::RunPlan plan;
      long steps = 0, calls = 0; // timed steps, timed kernel calls
    };
    std::vector<Layout> lays;
    for (const std::string& layout : layouts)
      lays.push_back({layout, pm::make_run_plan(make_case(c, layout))});
    for (Layout& lay : lays) {
      if (g_weights)
        add_weights(lay.plan.simulation);
      pm::Simulation& sim = *lay.plan.simulation;
      const pm::StableStep st = lay.plan.time_step.stable;
      // Forces at t = 0 do not depend on v, so setting v after the plan is built gives the
      // same trajectory as setting it before.
      thermal_velocities(sim.mutable_state());
      const std::size_t n = sim.state().particles.size();
      const Footprint fp = footprint(sim);
      const double bpp = double(fp.total()) / double(n);
      auto per = [n](std::size_t nbytes) { return double(nbytes) / double(n); };
      std::printf("# %s, laws %s: N = %zu, lattice %s, %zu bond classes, kernel %s "
                  "(Simulation::kernel_name) / %s (pm::bond_kernel_isa), dt = %.6e s (%.3f of "
                  "the Gershgorin bound %.4e s), %.1f B/particle (x %.1f v %.1f f %.1f tags %.1f "
                  "neighbour %.1f class %.1f initial %.1f groups %.1f)\n",
                  c.name.c_str(), lay.name.c_str(), n, c.lattice.c_str(),
                  sim.model().classes.size() - 1, sim.kernel_name(), pm::bond_kernel_isa(),
                  sim.model().dt, sim.model().dt / st.bound, st.bound, bpp, per(fp.x), per(fp.v),
                  per(fp.f), per(fp.tags), per(fp.neighbour), per(fp.bond_class), per(fp.initial),
                  per(fp.groups));

      // Warm-up (caches, page faults, clocks), then size the timed runs to >= `seconds`.
      long probe = std::max(2L, long(2e6 / double(n)));
      double t = run_steps(sim, probe, 1).wall;
      while (t < 0.2) {
        probe *= 2;
        t = run_steps(sim, probe, 1).wall;
      }
      for (int th : thread_counts) // warm the thread pool at each count
        run_steps(sim, std::max(1L, probe / 4), th);
      lay.steps = std::max(1L, long(std::ceil(seconds * double(probe) / t)));
      // The kernel alone: about half the step's timed duration.
      lay.calls = std::max(1L, lay.steps / 2);
    }

    // Repetitions interleaved over layouts and thread counts, so background load hits all
    // alike. Rate per CPU-second of our threads: a check of how much descheduling
    // (background load) cost; equal to the wall-clock rate on a quiet machine.
    const std::size_t nk = lays.size() * thread_counts.size() * scenarios.size();
    std::vector<std::vector<double>> rate(nk), krate(nk), kcpu(nk), bg(nk), cpu_rate(nk), comp(nk);
    auto key = [&](std::size_t y, std::size_t k, std::size_t l) {
      return (y * thread_counts.size() + k) * scenarios.size() + l;
    };
    for (int r = 0; r < reps; ++r)
      for (std::size_t y = 0; y < lays.size(); ++y)
        for (std::size_t k = 0; k < thread_counts.size(); ++k)
          for (std::size_t l = 0; l < scenarios.size(); ++l) {
            pm::Simulation& sim = *lays[y].plan.simulation;
            const std::size_t n = sim.state().particles.size();
            const long steps = lays[y].steps;
            const std::size_t kl = key(y, k, l);
            Competitor competitor;
            if (scenarios[l])
              competitor = start_competitor();
            const Timing tm = run_steps(sim, steps, thread_counts[k]);
            // The bond kernel alone on the current (thermal, intact) state, on a copy.
            omp_set_num_threads(std::abs(thread_counts[k]));
            pm::Particles p = sim.state().particles;
            std::vector<std::uint8_t> over;
            const double kc0 = process_cpu_seconds();
            const auto k0 = std::chrono::steady_clock::now();
            for (long call = 0; call < lays[y].calls; ++call)
              pm::compute_bond_forces(sim.state().slots, sim.model().classes, p, over);
            const double kt =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - k0).count();
            const double kc = process_cpu_seconds() - kc0;
            if (scenarios[l])
              comp[kl].push_back(stop_competitor(competitor));
            rate[kl].push_back(double(n) * double(steps) / tm.wall);
            krate[kl].push_back(double(n) * double(lays[y].calls) / kt);
            kcpu[kl].push_back(double(n) * double(lays[y].calls) * std::abs(thread_counts[k]) / kc);
            bg[kl].push_back(tm.bg_pct);
            cpu_rate[kl].push_back(double(n) * double(steps) * std::abs(thread_counts[k]) / tm.cpu);
          }
    for (std::size_t y = 0; y < lays.size(); ++y) {
      const pm::Simulation& sim = *lays[y].plan.simulation;
      const std::size_t n = sim.state().particles.size();
      const double bpp = double(footprint(sim).total()) / double(n);
      const std::string health = sim.health_check();
      const std::uint64_t broken = sim.state().broken_bonds;
      if (!health.empty() || broken != 0) {
        std::fprintf(stderr, "%s, laws %s: unhealthy run (%s), %llu broken bonds\n", c.name.c_str(),
                     lays[y].name.c_str(), health.c_str(), (unsigned long long)broken);
        ++failures;
      }
      for (std::size_t l = 0; l < scenarios.size(); ++l)
        for (std::size_t k = 0; k < thread_counts.size(); ++k) {
          const std::size_t kl = key(y, k, l);
          const auto [lo, hi] = std::minmax_element(rate[kl].begin(), rate[kl].end());
          rows.push_back({c.name, lays[y].name, sim.kernel_name(), median(krate[kl]),
                          median(kcpu[kl]), n, thread_counts[k], scenarios[l], lays[y].steps, reps,
                          median(rate[kl]), *lo, *hi, bpp,
                          *std::max_element(bg[kl].begin(), bg[kl].end()), median(cpu_rate[kl]),
                          comp[kl].empty() ? 0.0 : median(comp[kl])});
        }
    }
    std::fflush(stdout);
  }

  const std::string load_after = loadavg();
  std::printf("\n# /proc/loadavg before: %s; after: %s\n", load_before.c_str(), load_after.c_str());
  auto one_thread = [&](const Row& r) {
    for (const Row& o : rows)
      if (o.name == r.name && o.layout == r.layout && o.loaded == r.loaded && o.threads == 1)
        return o.med;
    return 0.0;
  };
  // The single-law row of the same lattice, load and threads (if it was timed).
  auto single = [&](const Row& r) -> const Row* {
    for (const Row& o : rows)
      if (o.name == r.name && o.layout == "single" && o.loaded == r.loaded &&
          o.threads == r.threads)
        return &o;
    return nullptr;
  };
  auto ratio = [](double a, const Row* b, double Row::*field) {
    char buf[32] = "-";
    if (b && b->*field > 0)
      std::snprintf(buf, sizeof buf, "%.2fx", a / (b->*field));
    return std::string(buf);
  };
  std::printf(
      "\n| lattice | laws | kernel | N | load | threads | steps | median particle-steps/s | "
      "min | max | B/particle | vs 1 thread, same load | bg CPU %% (max) | competitor "
      "CPU %% | bond kernel alone [p-evals/s] | per CPU-s | step vs single | kernel vs single | "
      "kernel per CPU-s vs single |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    const double base = one_thread(r);
    char speedup[32] = "-";
    if (base > 0 && r.threads != 1)
      std::snprintf(speedup, sizeof speedup, "%.2fx", r.med / base);
    char comp[16] = "-";
    if (r.loaded)
      std::snprintf(comp, sizeof comp, "%.0f", r.competitor_pct);
    const Row* s1 = single(r);
    std::printf("| %s | %s | %s | %zu | %s | %s | %ld | %.3e | %.3e | %.3e | %.1f | %s | %.0f | %s "
                "| %.3e | %.3e | %s | %s | %s |\n",
                r.name.c_str(), r.layout.c_str(), r.kernel.c_str(), r.n,
                r.loaded ? "loaded" : "unloaded", threads_label(r.threads).c_str(), r.steps, r.med,
                r.lo, r.hi, r.bpp, speedup, r.bg_max, comp, r.kernel_rate, r.kernel_cpu,
                ratio(r.med, s1, &Row::med).c_str(),
                ratio(r.kernel_rate, s1, &Row::kernel_rate).c_str(),
                ratio(r.kernel_cpu, s1, &Row::kernel_cpu).c_str());
  }
  std::printf("\n");
  for (const Row& r : rows) {
    const double base = one_thread(r);
    const Row* s1 = single(r);
    std::printf("RESULT case=%s laws=%s kernel=%s N=%zu load=%s threads=%s steps=%ld reps=%d "
                "median=%.6e min=%.6e max=%.6e bytes_per_particle=%.2f speedup=%.4f "
                "bg_cpu_pct_max=%.0f per_cpu_time=%.6e competitor_cpu_pct=%.0f "
                "kernel_median=%.6e kernel_per_cpu_time=%.6e vs_single=%.4f kernel_vs_single=%.4f "
                "kernel_per_cpu_vs_single=%.4f seed=%u "
                "wait_policy=%s spincount=%s\n",
                r.name.c_str(), r.layout.c_str(), r.kernel.c_str(), r.n,
                r.loaded ? "loaded" : "unloaded", threads_label(r.threads).c_str(), r.steps, r.reps,
                r.med, r.lo, r.hi, r.bpp, base > 0 ? r.med / base : 0.0, r.bg_max, r.cpu_rate,
                r.competitor_pct, r.kernel_rate, r.kernel_cpu, s1 ? r.med / s1->med : 0.0,
                s1 ? r.kernel_rate / s1->kernel_rate : 0.0,
                s1 ? r.kernel_cpu / s1->kernel_cpu : 0.0, kSeed, env_or("OMP_WAIT_POLICY", "unset"),
                env_or("GOMP_SPINCOUNT", "unset"));
  }
  return failures == 0 ? 0 : 1;
}
