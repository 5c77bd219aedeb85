// Fragment analytics: bridges and components on hand-built graphs (the single-bond hinge,
// a dangling chain), the distribution statistics on known splits, the fits on data that
// follow them exactly, and a run pulled apart ending in several fragments.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "pm/fragments.hpp"
#include "pm/run/run_fragments.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/runner.hpp"

namespace {

using Bonds = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// Two triangles {0,1,2} and {3,4,5} joined by the single bond 2-3 (a hinge), and a chain
// 5-6-7 hanging off the second triangle.
const Bonds kHinge = {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}, {4, 5}, {3, 5}, {5, 6}, {6, 7}};

struct Points {
  std::array<std::vector<double>, 3> x, v;
};

pm::FragmentInput input(std::size_t n, const Bonds& bonds, Points& pts, double mass = 1.0) {
  pm::FragmentInput in;
  in.dim = 2;
  in.site_measure = 1.0;
  for (int d = 0; d < 2; ++d) {
    pts.x[d].assign(n, 0.0);
    pts.v[d].assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      pts.x[d][i] = double(i) + d;
      pts.v[d][i] = d == 0 ? double(i) : 0.0;
    }
    in.x[d] = pts.x[d].data();
    in.v[d] = pts.v[d].data();
  }
  in.mass.assign(n, mass);
  in.bonds = bonds;
  return in;
}

TEST(Fragments, BridgesOfHandBuiltGraphs) {
  EXPECT_EQ(pm::bridge_bonds(3, {{0, 1}, {1, 2}, {0, 2}}), (std::vector<std::uint8_t>{0, 0, 0}));
  EXPECT_EQ(pm::bridge_bonds(3, {{0, 1}, {1, 2}}), (std::vector<std::uint8_t>{1, 1}));
  EXPECT_EQ(pm::bridge_bonds(8, kHinge), (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 0, 0, 1, 1}));
  // A square with a diagonal has no bridge; a lone bond is one.
  EXPECT_EQ(pm::bridge_bonds(4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}}),
            (std::vector<std::uint8_t>(5, 0)));
  EXPECT_EQ(pm::bridge_bonds(5, {{3, 4}}), (std::vector<std::uint8_t>{1}));
}

TEST(Fragments, ConnectedRuleKeepsTheHingeTwoEdgeRuleCutsIt) {
  Points pts;
  const auto plain = pm::analyse_fragments(input(8, kHinge, pts), {pm::FragmentRule::Connected, 2});
  ASSERT_EQ(plain.fragments.size(), 1u);
  EXPECT_EQ(plain.count, 1u);
  EXPECT_DOUBLE_EQ(plain.largest_mass_fraction, 1.0);

  const auto cut =
      pm::analyse_fragments(input(8, kHinge, pts), {pm::FragmentRule::TwoEdgeConnected, 2});
  // Two triangles, and the chain's particles 6 and 7 as one-particle debris.
  ASSERT_EQ(cut.fragments.size(), 4u);
  EXPECT_EQ(cut.count, 2u);
  EXPECT_EQ(cut.debris_count, 2u);
  EXPECT_EQ(cut.fragments[0].particles, 3u);
  EXPECT_EQ(cut.fragments[1].particles, 3u);
  EXPECT_DOUBLE_EQ(cut.debris_mass_fraction, 2.0 / 8.0);
  EXPECT_EQ(cut.fragment_of[0], cut.fragment_of[2]);
  EXPECT_NE(cut.fragment_of[2], cut.fragment_of[3]);
  EXPECT_NE(cut.fragment_of[6], cut.fragment_of[7]);
  // Centre of mass and momentum of the first triangle (x = i + d, vx = i).
  const pm::Fragment& t = cut.fragments[cut.fragment_of[0]];
  EXPECT_DOUBLE_EQ(t.centre[0], 1.0);
  EXPECT_DOUBLE_EQ(t.centre[1], 2.0);
  EXPECT_DOUBLE_EQ(t.velocity[0], 1.0);
  // Equivalent size: the disc of area 3 site measures.
  EXPECT_DOUBLE_EQ(t.size, 2.0 * std::sqrt(3.0 / std::numbers::pi));
}

// Fragments of 1, 4, 9, 16 and 25 particles (sizes proportional to 1..5 in 2-D), with masses
// chosen so that the passing curve is exactly a given distribution at every fragment size.
pm::FragmentAnalysis split_following(const std::vector<double>& passing_at_size) {
  const std::vector<std::uint32_t> counts = {1, 4, 9, 16, 25};
  Points pts;
  std::uint32_t n = 0;
  for (auto c : counts)
    n += c;
  Bonds bonds; // each fragment a clique-free ring (2-edge-connected) of its particles
  std::uint32_t first = 0;
  std::vector<double> mass(n);
  double previous = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const std::uint32_t c = counts[k];
    if (c >= 3)
      for (std::uint32_t a = 0; a < c; ++a)
        bonds.emplace_back(first + a, first + (a + 1) % c);
    else if (c == 2)
      bonds.emplace_back(first, first + 1);
    for (std::uint32_t a = 0; a < c; ++a)
      mass[first + a] = (passing_at_size[k] - previous) / c;
    previous = passing_at_size[k];
    first += c;
  }
  pm::FragmentInput in = input(n, bonds, pts);
  in.mass = mass;
  return pm::analyse_fragments(in, {pm::FragmentRule::TwoEdgeConnected, 1});
}

double size_of_count(double c) {
  return 2.0 * std::sqrt(c / std::numbers::pi);
}

TEST(Fragments, StatisticsOfAKnownSplit) {
  const auto a = split_following({0.1, 0.3, 0.45, 0.7, 1.0});
  ASSERT_EQ(a.fragments.size(), 5u);
  EXPECT_NEAR(a.total_mass, 1.0, 1e-15);
  EXPECT_NEAR(a.largest_mass_fraction, 0.3, 1e-12); // 25 particles with 0.3 of the mass
  ASSERT_EQ(a.passing.size(), 5u);
  EXPECT_NEAR(a.passing[2].second, 0.45, 1e-12);
  EXPECT_DOUBLE_EQ(a.p50, size_of_count(16)); // 0.45 < 0.5 <= 0.7
  EXPECT_DOUBLE_EQ(a.p80, size_of_count(25));
  // Original size: the disc of all 55 particles (8.37 site units); one tenth of it, 0.837,
  // is below even the one-particle fragment's size 1.128: nothing passes, t10 = 0.
  EXPECT_DOUBLE_EQ(a.original_size, size_of_count(55));
  EXPECT_DOUBLE_EQ(a.t10, 0.0);
}

TEST(Fragments, FitsRecoverRosinRammlerAndGatesGaudinSchuhmann) {
  // Rosin-Rammler with d63 = 2.5 site sizes and n = 1.7 at the first four sizes.
  const double d63 = 2.5 * size_of_count(1), n_rr = 1.7;
  std::vector<double> p;
  for (double c : {1.0, 4.0, 9.0, 16.0})
    p.push_back(1 - std::exp(-std::pow(size_of_count(c) / d63, n_rr)));
  p.push_back(1.0);
  const auto rr = split_following(p);
  ASSERT_EQ(rr.rosin_rammler.points, 4u);
  EXPECT_NEAR(rr.rosin_rammler.scale, d63, 1e-9 * d63);
  EXPECT_NEAR(rr.rosin_rammler.exponent, n_rr, 1e-9);
  EXPECT_NEAR(rr.rosin_rammler.r2, 1.0, 1e-12);
  // Gates-Gaudin-Schuhmann with dmax = 6 site sizes and m = 0.8.
  const double dmax = 6 * size_of_count(1), m = 0.8;
  p.clear();
  for (double c : {1.0, 4.0, 9.0, 16.0})
    p.push_back(std::pow(size_of_count(c) / dmax, m));
  p.push_back(1.0);
  const auto g = split_following(p);
  EXPECT_NEAR(g.gates_gaudin_schuhmann.scale, dmax, 1e-9 * dmax);
  EXPECT_NEAR(g.gates_gaudin_schuhmann.exponent, m, 1e-9);
  EXPECT_LT(g.rosin_rammler.r2, 1.0 - 1e-6); // the other law does not fit exactly
}

// The printed summary shows the fits only with 6 sizes between 5 % and 95 % passing, and
// flags a characteristic size beyond the specimen.
TEST(Fragments, SummaryPrintsFitsOnlyWithEnoughSizes) {
  pm::RunFragments f;
  f.analysis = split_following({0.1, 0.3, 0.45, 0.7, 1.0}); // 4 sizes in (5 %, 95 %)
  ASSERT_EQ(f.analysis.rosin_rammler.points, 4u);           // the analysis fits them
  std::ostringstream few;
  pm::print_fragment_summary(f, few);
  EXPECT_NE(few.str().find("not fitted: only 4 sizes with 5 % < passing < 95 % (a fit needs 6)"),
            std::string::npos)
      << few.str();
  EXPECT_EQ(few.str().find("d63 ="), std::string::npos) << few.str();
  // Seven sizes in range and a d63 ten times the specimen: printed, with the warning.
  f.analysis.passing.clear();
  for (int k = 1; k <= 7; ++k)
    f.analysis.passing.emplace_back(0.001 * k, 0.1 * k);
  f.analysis.passing.emplace_back(0.01, 1.0);
  f.analysis.original_size = 0.01;
  f.analysis.rosin_rammler = {0.1, 1.2, 0.99, 7};
  f.analysis.gates_gaudin_schuhmann = {0.009, 0.9, 0.98, 7};
  std::ostringstream many;
  pm::print_fragment_summary(f, many);
  EXPECT_NE(many.str().find("d63 = 0.1 m (WARNING: beyond the specimen size"), std::string::npos)
      << many.str();
  EXPECT_NE(many.str().find("dmax = 0.009 m, m = 0.9"), std::string::npos) << many.str();
}

TEST(Fragments, AStripPulledApartEndsInSeveralFragments) {
  pm::RunPlan plan = pm::make_run_plan(
      pm::read_case_file(std::string(PMFRAG_TEST_DATA_DIR) + "/cases/paraview_2d.toml"));
  const std::string out = (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "fragment_tests").string();
  pm::RunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  opt.overwrite = true;
  std::ostringstream log;
  const pm::RunSummary s = pm::run(plan, opt, log);
  const pm::RunReader run(s.output_path);
  const auto start = pm::fragments_of_run(run, 0.0, {});
  EXPECT_EQ(start.analysis.count, 1u) << "intact at t = 0";
  EXPECT_EQ(start.analysis.debris_count, 0u);
  const auto end = pm::fragments_of_run(run, std::nullopt, {});
  EXPECT_GE(end.analysis.count, 2u);
  double mass = 0;
  std::size_t particles = 0;
  for (const pm::Fragment& f : end.analysis.fragments) {
    mass += f.mass;
    particles += f.particles;
  }
  EXPECT_EQ(particles, plan.counts.particles);
  EXPECT_NEAR(mass, end.specimen_mass, 1e-12 * mass);
  // The two ends move apart at +-150 m/s: the fragments' momenta cancel (symmetric pull).
  double px = 0;
  for (const pm::Fragment& f : end.analysis.fragments)
    px += f.mass * f.velocity[0];
  EXPECT_LT(std::abs(px), 1e-6 * end.specimen_mass * 150);
  // Plain connectivity never finds more pieces than the two-edge rule.
  const auto plain = pm::fragments_of_run(run, std::nullopt, {pm::FragmentRule::Connected, 2});
  EXPECT_LE(plain.analysis.fragments.size(), end.analysis.fragments.size());
  // Every frame stores each particle's fragment rank (ParaView colours by it): the same
  // pieces the analysis of the run file finds, frame by frame.
  for (std::size_t k = 0; k < run.frames().size(); ++k) {
    const pm::FrameRecord f = run.frame(k);
    const auto a = pm::fragments_of_run(run, run.frames()[k].time, {});
    ASSERT_EQ(f.fragment.size(), plan.counts.particles);
    for (std::size_t i = 0; i < f.fragment.size(); ++i)
      ASSERT_EQ(f.fragment[i], a.analysis.fragment_of[i]) << "frame " << k << " particle " << i;
  }
  EXPECT_EQ(run.frame(0).fragment, std::vector<std::uint32_t>(plan.counts.particles, 0u));
}

} // namespace
