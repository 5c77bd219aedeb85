// The contact Verlet list with partial updates (pm/contact_pair_list.hpp): through whole
// fracturing runs it lists every allowed pair within activation (brute force, every step),
// sorted, with the right bond slots; it lists exactly the same pairs within activation, in
// the same order, as the list rebuilt in full whenever anything moved (so the contact forces
// are bitwise the same); and thread count, snapshots and checkpoint files do not change it.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

constexpr double kActivation = 0.1 * r0; // the paper's r1
constexpr double kSkin = 0.3 * r0;

// R = 10 r0 (the paper's) in 3-D; 4 r0 in 2-D, so that the candidate filter matters: the
// blocks' faces, 2.6 r0 apart at t = 0, are candidates, the particles behind them not.
void set_contacts(pm::ModelSpec& s, pm::ContactMode mode, double radius) {
  s.contacts.mode = mode;
  s.contacts.law.activation = kActivation;
  s.contacts.law.stiffness = 20 * k;
  s.contacts.candidate_radius = radius;
  s.contacts.skin = kSkin;
}

// 2-D: two (7,14) blocks breaking at peak force, 500 m/s each, smashed into each other: the
// front shatters, debris flies off at up to ~1000 m/s while the backs move as blocks.
pm::Simulation smash_2d(pm::ContactMode mode) {
  pm::ModelSpec s = hex_spec(27 * r0, 10 * r0, 7, 14, pm::BreakRule::PeakForce);
  s.specimen.voids = {pm::make_box(2, {12.2 * r0, -r0, 0}, {14.8 * r0, 11 * r0, 0})};
  s.groups = {{"left", pm::make_box(2, {-r0, -r0, 0}, {12.2 * r0, 11 * r0, 0})},
              {"right", pm::make_box(2, {14.8 * r0, -r0, 0}, {28 * r0, 11 * r0, 0})}};
  s.initial_velocities = {{"left", 1, {500, 0, 0}}, {"right", 1, {-500, 0, 0}}};
  set_contacts(s, mode, 4 * r0);
  return make_sim(s, 0.3, 0.1);
}

// 3-D: a BCC cube breaking at peak force with random velocities of 400 m/s rms: it comes
// apart into fragments and single particles with a wide spread of speeds.
pm::Simulation burst_3d(pm::ContactMode mode, double edge = 5 * r0) {
  pm::ModelSpec s = bcc_spec(edge);
  s.bond_types[0].rule = pm::BreakRule::PeakForce;
  set_contacts(s, mode, 10 * r0);
  return make_sim(s, 0.3, 0.1, [](pm::State& st) { random_velocities(st, 400.0, 7); });
}

double dist2(const pm::Particles& p, std::size_t i, std::size_t j) {
  double r2 = 0;
  for (int d = 0; d < p.dim; ++d) {
    const double e = p.x[d][i] - p.x[d][j];
    r2 += e * e;
  }
  return r2;
}

std::vector<std::uint64_t> packed(const pm::ContactPairList& l) {
  std::vector<std::uint64_t> v(l.size());
  for (std::size_t q = 0; q < l.size(); ++q)
    v[q] = std::uint64_t(l.pair_i()[q]) << 32 | l.pair_j()[q];
  return v;
}

// The listed pairs closer than activation, in list order.
std::vector<std::uint64_t> within_activation(const pm::ContactPairList& l, const pm::Particles& p) {
  std::vector<std::uint64_t> v;
  for (std::size_t q = 0; q < l.size(); ++q)
    if (dist2(p, l.pair_i()[q], l.pair_j()[q]) < kActivation * kActivation)
      v.push_back(std::uint64_t(l.pair_i()[q]) << 32 | l.pair_j()[q]);
  return v;
}

struct RunStats {
  std::size_t steps = 0, max_within = 0, updates = 0, full = 0, movers = 0, max_listed = 0;
};

// Steps sim to t_end; after every step checks the list of a ContactPairList kept alongside
// (as Contacts keeps its own, updated once per step at the step's positions) against brute
// force over all pairs, and against the list rebuilt in full whenever anything moved.
void check_run(pm::Simulation& sim, double t_end, RunStats& st) {
  const bool paper = sim.contacts().settings().mode == pm::ContactMode::Paper;
  const double kRadius = sim.contacts().settings().candidate_radius;
  const pm::Particles& p = sim.state().particles;
  const std::size_t n = p.size();
  // Independent candidates: within R at t = 0.
  std::vector<std::uint8_t> candidate(paper ? n * n : 0);
  for (std::size_t i = 0; i < n && paper; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      candidate[i * n + j] = dist2(p, i, j) <= kRadius * kRadius;
  const double R = paper ? kRadius : 0.0;
  pm::ContactPairList partial(kActivation + kSkin, kSkin, R, p, sim.state().slots);
  pm::ContactPairList full(kActivation + kSkin, kSkin, R, p, sim.state().slots, 0.0);
  while (sim.state().time < t_end) {
    sim.step();
    ++st.steps;
    const pm::BondSlots& sl = sim.state().slots;
    partial.update(p, sl);
    full.update(p, sl);
    const std::vector<std::uint64_t> got = packed(partial);
    // Sorted ascending (i, j), i < j, no repeats; every pair allowed; slots right.
    for (std::size_t q = 0; q < got.size(); ++q) {
      const std::uint32_t i = partial.pair_i()[q], j = partial.pair_j()[q];
      ASSERT_LT(i, j);
      ASSERT_LT(j, n);
      if (q > 0) {
        ASSERT_LT(got[q - 1], got[q]) << "step " << st.steps;
      }
      if (paper) {
        ASSERT_TRUE(candidate[i * n + j]) << i << "-" << j << " is not a paper candidate";
      }
      std::uint32_t slot = pm::kNoBondSlot;
      for (int kk = 0; kk < sl.stride; ++kk)
        if (sl.neighbour[sl.slot(i, kk)] == j)
          slot = std::uint32_t(sl.slot(i, kk));
      ASSERT_EQ(partial.pair_slot()[q], slot) << i << "-" << j;
    }
    // Brute force: every allowed pair within activation is listed.
    std::size_t within = 0, active = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        if (dist2(p, i, j) >= kActivation * kActivation || (paper && !candidate[i * n + j]))
          continue;
        ++within;
        ASSERT_TRUE(std::binary_search(got.begin(), got.end(), std::uint64_t(i) << 32 | j))
            << "pair " << i << "-" << j << " within activation is not listed at step " << st.steps;
        bool intact = false;
        for (int kk = 0; kk < sl.stride; ++kk)
          intact = intact || (sl.neighbour[sl.slot(i, kk)] == j && sl.intact(sl.slot(i, kk)));
        active += !intact;
      }
    // Within activation: the same pairs in the same order as the full-rebuild list.
    ASSERT_EQ(within_activation(partial, p), within_activation(full, p)) << "step " << st.steps;
    // The simulation's own list found no more active contacts at these positions (its
    // force pass ran before this step's breaks, which can only add contacts).
    ASSERT_LE(sim.contacts().active_pairs(), active) << "step " << st.steps;
    st.max_within = std::max(st.max_within, within);
    st.max_listed = std::max(st.max_listed, partial.size());
  }
  EXPECT_EQ(sim.health_check(), "");
  st.updates = partial.rebuilds();
  st.full = partial.full_rebuilds();
  st.movers = partial.movers_searched();
  std::printf("%zu particles, %zu steps: %zu updates (%zu full, %zu rebuilds of the full-only "
              "list), %zu movers searched, up to %zu pairs within activation, %zu listed\n",
              n, st.steps, st.updates, st.full, full.rebuilds(), st.movers, st.max_within,
              st.max_listed);
}

void run_and_check(pm::Simulation& sim, double t_end) {
  RunStats st;
  check_run(sim, t_end, st);
  if (::testing::Test::HasFatalFailure())
    return;
  EXPECT_GT(st.max_within, 0u) << "the run should bring pairs within activation";
  EXPECT_GT(st.updates, st.full) << "partial updates should have happened";
  EXPECT_GT(st.movers, 0u);
}

TEST(ContactPairList, ListsEveryPairWithinActivationThroughA2DSmashPaper) {
  pm::Simulation sim = smash_2d(pm::ContactMode::Paper);
  run_and_check(sim, 6 * r0 / 500.0);
}

TEST(ContactPairList, ListsEveryPairWithinActivationThroughA2DSmashDynamic) {
  pm::Simulation sim = smash_2d(pm::ContactMode::Dynamic);
  run_and_check(sim, 6 * r0 / 500.0);
}

TEST(ContactPairList, ListsEveryPairWithinActivationThroughA3DBurstPaper) {
  pm::Simulation sim = burst_3d(pm::ContactMode::Paper);
  run_and_check(sim, 4 * r0 / 400.0);
}

TEST(ContactPairList, ListsEveryPairWithinActivationThroughA3DBurstDynamic) {
  pm::Simulation sim = burst_3d(pm::ContactMode::Dynamic);
  run_and_check(sim, 4 * r0 / 400.0);
}

// A list that moves nothing does nothing; one particle moved just over skin / 2 is a partial
// update that searches one particle and finds its new partner.
TEST(ContactPairList, OneMoverIsOnePartialUpdate) {
  pm::Simulation sim = make_sim(hex_spec(10 * r0, 8 * r0), 0.2);
  pm::Particles p = sim.state().particles;
  const pm::BondSlots& sl = sim.state().slots;
  pm::ContactPairList l(kActivation + kSkin, kSkin, 0.0, p, sl);
  EXPECT_EQ(l.size(), 0u) << "no pairs within 0.4 r0 in the intact lattice";
  EXPECT_FALSE(l.update(p, sl));
  // Move particle 0 onto its bonded neighbour's position, 0.05 r0 short of it.
  const std::uint32_t j = sl.neighbour[sl.slot(0, 0)];
  ASSERT_NE(j, 0u);
  const double dx = p.x[0][j] - p.x[0][0], dy = p.x[1][j] - p.x[1][0];
  const double len = std::hypot(dx, dy);
  p.x[0][0] += dx * (1 - 0.05 * r0 / len);
  p.x[1][0] += dy * (1 - 0.05 * r0 / len);
  EXPECT_TRUE(l.update(p, sl));
  EXPECT_EQ(l.full_rebuilds(), 1u) << "the one at construction";
  EXPECT_EQ(l.movers_searched(), 1u);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l.pair_i()[0], 0u);
  EXPECT_EQ(l.pair_j()[0], j);
  EXPECT_EQ(l.pair_slot()[0], sl.slot(0, 0));
  // Everyone moved: more than the mover fraction, a full rebuild with the same pair.
  for (int d = 0; d < 2; ++d)
    for (double& x : p.x[d])
      x += 0.2 * r0;
  EXPECT_TRUE(l.update(p, sl));
  EXPECT_EQ(l.full_rebuilds(), 2u);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l.pair_j()[0], j);
}

struct Final {
  std::vector<double> x[3], v[3];
  pm::ContactPairListState list;
};

Final final_of(const pm::Simulation& sim) {
  Final f;
  for (int d = 0; d < 3; ++d) {
    f.x[d] = sim.state().particles.x[d];
    f.v[d] = sim.state().particles.v[d];
  }
  f.list = sim.snapshot().contacts.list;
  return f;
}

void expect_same(const Final& a, const Final& b, const char* what) {
  for (int d = 0; d < 3; ++d) {
    ASSERT_EQ(a.x[d].size(), b.x[d].size());
    EXPECT_EQ(0, std::memcmp(a.x[d].data(), b.x[d].data(), a.x[d].size() * sizeof(double)))
        << what << ": positions " << d;
    EXPECT_EQ(0, std::memcmp(a.v[d].data(), b.v[d].data(), a.v[d].size() * sizeof(double)))
        << what << ": velocities " << d;
    EXPECT_EQ(a.list.reference[d], b.list.reference[d]) << what;
  }
  EXPECT_EQ(a.list.pair_i, b.list.pair_i) << what;
  EXPECT_EQ(a.list.pair_j, b.list.pair_j) << what;
  EXPECT_EQ(a.list.pair_slot, b.list.pair_slot) << what;
  EXPECT_EQ(a.list.cell_origin, b.list.cell_origin) << what;
  EXPECT_EQ(a.list.rebuilds, b.list.rebuilds) << what;
  EXPECT_EQ(a.list.full_rebuilds, b.list.full_rebuilds) << what;
  EXPECT_EQ(a.list.movers, b.list.movers) << what;
}

// 2 000 particles (above the parallel thresholds of the searches), 300 steps.
constexpr double kEdge = 10 * r0;
constexpr int kSteps = 300;

TEST(ContactPairList, OneAndTwoThreadsAndARestartGiveTheSameRunBitwise) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    pm::Simulation sim = burst_3d(pm::ContactMode::Dynamic, kEdge);
    for (int s = 0; s < kSteps; ++s)
      sim.step();
    return final_of(sim);
  };
  const Final one = run(1), two = run(2);
  EXPECT_GT(one.list.rebuilds, one.list.full_rebuilds) << "partial updates should have happened";
  EXPECT_GT(one.list.pair_i.size(), 0u);
  expect_same(one, two, "1 vs 2 threads");

  // Snapshot at mid-run, through a checkpoint file, into a fresh simulation on 1 thread.
  omp_set_num_threads(2);
  pm::Simulation a = burst_3d(pm::ContactMode::Dynamic, kEdge);
  for (int s = 0; s < kSteps / 2; ++s)
    a.step();
  const std::string dir =
      (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "contact_pair_list").string();
  std::filesystem::create_directories(dir);
  pm::CheckpointData cd;
  cd.case_toml = "# test";
  cd.simulation = a.snapshot();
  ASSERT_EQ(cd.simulation.contacts.list.cell_origin.size(), 3u);
  pm::write_checkpoint(dir + "/mid.h5", cd);
  const pm::CheckpointData back = pm::read_checkpoint(dir + "/mid.h5");
  omp_set_num_threads(1);
  pm::Simulation b = burst_3d(pm::ContactMode::Dynamic, kEdge);
  b.restore(back.simulation);
  for (int s = kSteps / 2; s < kSteps; ++s)
    b.step();
  omp_set_num_threads(2);
  expect_same(one, final_of(b), "restarted from a checkpoint file");
}

// A checkpoint from before the partial updates has no cell origin: the list stays valid and
// the first update with a mover rebuilds it in full.
TEST(ContactPairList, StateWithoutCellOriginRebuildsInFull) {
  pm::Simulation sim = burst_3d(pm::ContactMode::Dynamic);
  for (int s = 0; s < 40; ++s)
    sim.step();
  pm::ContactPairList l(kActivation + kSkin, kSkin, 0.0, sim.state().particles, sim.state().slots);
  pm::ContactPairListState st = l.save();
  st.cell_origin.clear();
  l.restore(st);
  pm::Particles p = sim.state().particles;
  p.x[0][3] += kSkin; // one mover
  EXPECT_TRUE(l.update(p, sim.state().slots));
  EXPECT_EQ(l.full_rebuilds(), 2u);
  EXPECT_EQ(l.save().cell_origin.size(), 3u);
}

TEST(ContactPairList, CheckpointWithAMalformedCellOriginIsRefused) {
  pm::Simulation sim = burst_3d(pm::ContactMode::Dynamic);
  const std::string dir =
      (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "contact_pair_list").string();
  std::filesystem::create_directories(dir);
  pm::CheckpointData cd;
  cd.case_toml = "# test";
  cd.simulation = sim.snapshot();
  cd.simulation.contacts.list.cell_origin = {0.0, 1.0};
  pm::write_checkpoint(dir + "/bad_origin.h5", cd);
  try {
    (void)pm::read_checkpoint(dir + "/bad_origin.h5");
    FAIL() << "a 2-value cell origin was accepted";
  } catch (const pm::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell_origin"), std::string::npos) << e.what();
  }
  cd.simulation = sim.snapshot();
  cd.simulation.contacts.list.reference[0].pop_back();
  pm::write_checkpoint(dir + "/bad_reference.h5", cd);
  EXPECT_THROW((void)pm::read_checkpoint(dir + "/bad_reference.h5"), pm::OutputError);
}

} // namespace
