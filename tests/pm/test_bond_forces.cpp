// The bond kernel against a plain per-bond reference (PowerLaw::force through the slot API),
// on perturbed lattices with mixed bond classes, mixed force laws, per-bond rest lengths
// (site jitter), broken bonds and the fused half-kick.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>

#include <random>
#include <utility>

#include "pm/bond_forces.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

std::string phase_name(int a) {
  std::string s = "p";
  s += std::to_string(a);
  return s;
}

// Phases "p0".."p{n-1}" in vertical stripes, one bond type per phase pair (different k per
// pair), so there are n (n + 1) / 2 bond classes per shell and slot rows mix classes.
pm::ModelSpec striped_spec(pm::ModelSpec s, int phases, double width) {
  s.phases.clear();
  s.bond_types.clear();
  s.specimen.inclusions.clear();
  s.specimen.base_phase = "p0";
  for (int a = 0; a < phases; ++a) {
    s.phases.push_back({phase_name(a), rho * (1.0 + 0.1 * a)});
    if (a > 0)
      s.specimen.inclusions.push_back(
          {pm::make_box(s.specimen.lattice == pm::LatticeKind::Hex2D ? 2 : 3,
                        {a * width / phases, -1, -1}, {width + 1, 1, 1}),
           phase_name(a)});
  }
  for (int a = 0; a < phases; ++a)
    for (int b = a; b < phases; ++b) {
      pm::BondTypeSpec t;
      t.name = phase_name(a) + "-" + phase_name(b);
      t.phase_a = phase_name(a);
      t.phase_b = phase_name(b);
      t.nearest.k = k * (1.0 + 0.05 * (a + b));
      if (s.specimen.lattice == pm::LatticeKind::Bcc3D)
        t.next = pm::ShellLawSpec{7, 14, 0.5 * k * (1.0 + 0.05 * (a + b)), std::nullopt};
      t.rule = pm::BreakRule::PeakForce;
      s.bond_types.push_back(t);
    }
  return s;
}

// Checks compute_bond_forces (and the fused kick) against a per-bond PowerLaw::force sum, on
// the spec's lattice with random site offsets, some bonds broken and one over-stretched.
// With site jitter (slots.rest_scale) a bond of scale s has F_b(r) = s F_c(r / s) and its
// pre-filter compares r / s with the class's break length. kernel: the name
// bond_kernel_name must give for the spec's classes.
void check_against_reference(const pm::ModelSpec& spec, const std::string& kernel = "") {
  pm::BuiltModel b = pm::build_model(spec);
  b.model.classes.finalize();
  if (!kernel.empty()) {
    EXPECT_EQ(pm::bond_kernel_name(b.model.classes), kernel);
  }
  if (spec.site_jitter.fraction > 0) {
    ASSERT_FALSE(b.state.slots.rest_scale.empty()) << "the jittered lattice has rest scales";
  }
  pm::State& st = b.state;
  pm::Particles& p = st.particles;
  const std::size_t n = p.size();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.02 * r0, 0.02 * r0);
  for (int d = 0; d < p.dim; ++d)
    for (auto& x : p.x[d])
      x += u(rng);
  // Break a few bonds (both directions), and stretch one bond past its break length.
  for (std::size_t i = 3; i < n; i += 97)
    for (int kk = 0; kk < st.slots.stride; kk += 5) {
      const std::size_t s = st.slots.slot(i, kk);
      if (!st.slots.intact(s))
        continue;
      const std::size_t ps = st.slots.partner_slot(i, st.slots.neighbour[s]);
      st.slots.bond_class[s] = 0;
      st.slots.bond_class[ps] = 0;
    }
  const std::size_t stretched = n / 2;
  p.x[0][stretched] += 0.3 * r0;

  std::vector<std::uint8_t> over;
  pm::compute_bond_forces(st.slots, b.model.classes, p, over);

  const auto& t = b.model.classes;
  double scale = 0;
  std::vector<std::uint8_t> over_ref(over.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    double ref[3] = {0, 0, 0};
    for (int kk = 0; kk < st.slots.stride; ++kk) {
      const std::size_t s = st.slots.slot(i, kk);
      const int c = st.slots.bond_class[s];
      if (c == 0)
        continue;
      const std::uint32_t j = st.slots.neighbour[s];
      double e[3] = {0, 0, 0}, r2 = 0;
      for (int d = 0; d < p.dim; ++d) {
        e[d] = p.x[d][i] - p.x[d][j];
        r2 += e[d] * e[d];
      }
      const double r = std::sqrt(r2);
      const double sc = st.slots.scale(s);
      const double force = sc * t.classes[c].law.force(r / sc);
      for (int d = 0; d < p.dim; ++d)
        ref[d] += force / r * e[d];
      if (r / sc > t.classes[c].break_length)
        over_ref[i / pm::kBlock] = 1;
      scale = std::max(scale, std::abs(force));
    }
    for (int d = 0; d < p.dim; ++d)
      ASSERT_NEAR(p.f[d][i], ref[d], 1e-11 * scale + 1e-9 * std::abs(ref[d]))
          << "particle " << i << " component " << d;
  }
  EXPECT_EQ(over, over_ref);
  EXPECT_EQ(over[stretched / pm::kBlock], 1);

  // The fused kick gives the same f and v = v0 + dt/2 f/m.
  pm::Particles q = p;
  for (int d = 0; d < q.dim; ++d)
    for (std::size_t i = 0; i < n; ++i)
      q.v[d][i] = 0.5 + 0.001 * double(i % 13);
  const pm::Particles q0 = q;
  const double h = 1e-8;
  std::vector<std::uint8_t> over2;
  const pm::InverseMassTable inverse_mass(b.model.motion.data(), b.model.motion.size(), q.dim);
  pm::compute_bond_forces_and_kick(st.slots, b.model.classes, q, over2, inverse_mass, h);
  EXPECT_EQ(over2, over);
  for (int d = 0; d < q.dim; ++d)
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(q.f[d][i], p.f[d][i]);
      const double im = b.model.motion[q.motion[i]].inv_mass[d];
      ASSERT_NEAR(q.v[d][i], q0.v[d][i] + h * p.f[d][i] * im, 1e-15 * std::abs(q0.v[d][i]));
    }
}

// A specimen of several phases with their own force laws, laid out like a real one: phase
// stripe % laws.size() in vertical stripes of the given width (wide: phases in regions, most
// 8-particle chunks inside one law; one r0: the worst case, nearly every chunk and slot
// segment mixes laws). Bonds inside phase a have law laws[a]; bonds between two phases have
// the interface law. In BCC the next-nearest shell has the same law at half the stiffness.
struct Law {
  int p, q;
};
pm::ModelSpec mixed_law_spec(pm::ModelSpec s, const std::vector<Law>& laws, Law interface,
                             double stripe, double width) {
  const int phases = int(laws.size());
  const int dim = s.specimen.lattice == pm::LatticeKind::Hex2D ? 2 : 3;
  s.phases.clear();
  s.bond_types.clear();
  s.specimen.inclusions.clear();
  s.specimen.base_phase = "p0";
  for (int a = 0; a < phases; ++a)
    s.phases.push_back({phase_name(a), rho * (1.0 + 0.1 * a)});
  // Stripe edges at (u - 1/4) stripe, clear of the lattice sites.
  const int stripes = int(width / stripe) + 2;
  for (int u = 0; u < stripes; ++u)
    if (u % phases != 0)
      s.specimen.inclusions.push_back(
          {pm::make_box(dim, {(u - 0.25) * stripe, -1, -1}, {(u + 0.75) * stripe, 1, 1}),
           phase_name(u % phases)});
  for (int a = 0; a < phases; ++a)
    for (int b = a; b < phases; ++b) {
      const Law law = a == b ? laws[std::size_t(a)] : interface;
      pm::BondTypeSpec t;
      t.name = phase_name(a) + "-" + phase_name(b);
      t.phase_a = phase_name(a);
      t.phase_b = phase_name(b);
      t.nearest.p = law.p;
      t.nearest.q = law.q;
      t.nearest.k = k * (1.0 + 0.05 * (a + b));
      if (dim == 3)
        t.next = pm::ShellLawSpec{law.p, law.q, 0.5 * k * (1.0 + 0.05 * (a + b)), std::nullopt};
      t.rule = pm::BreakRule::PeakForce;
      s.bond_types.push_back(t);
    }
  return s;
}
pm::ModelSpec jittered(pm::ModelSpec s, double fraction = 0.05) {
  s.site_jitter = {fraction, 11};
  return s;
}

// The drop-weight case's laws: plates (7,14), ore (3,5), interfaces (2,10); the composite's
// four: (7,14), (3,5), (5,10) and (2,10) at the interfaces.
const std::vector<Law> kDropWeight = {{7, 14}, {3, 5}};
const std::vector<Law> kComposite = {{7, 14}, {3, 5}, {5, 10}};
constexpr Law kInterface{2, 10};

// Which kernel the tests above exercised; a build without -march=native must run the generic
// one (CI builds both, so both kernels are held to the same reference and tolerance).
TEST(BondForces, KernelIsaMatchesTheBuild) {
  const std::string isa = pm::bond_kernel_isa();
  std::printf("bond kernel: %s\n", isa.c_str());
  if (!PMFRAG_NATIVE_BUILD)
    EXPECT_EQ(isa, "generic");
  else
    EXPECT_TRUE(isa == "generic" || isa == "avx512") << isa;
}

TEST(BondForces, HexMatchesReferenceFewClasses) {
  check_against_reference(striped_spec(hex_spec(50 * r0, 12 * r0), 3, 50 * r0));
}
TEST(BondForces, HexMatchesReferenceManyClasses) {
  check_against_reference(striped_spec(hex_spec(50 * r0, 12 * r0), 4, 50 * r0));
}
TEST(BondForces, BccMatchesReference) {
  check_against_reference(striped_spec(bcc_spec(7 * r0), 2, 7 * r0));
}
TEST(BondForces, BccMatchesReferenceManyClasses) {
  check_against_reference(striped_spec(bcc_spec(7 * r0), 3, 7 * r0));
}
// The AVX-512 kernel holds a class table in one register up to 8 entries (class 0 included),
// in two up to 16, and gathers it beyond: 10 phases in stripes give 20 hex classes.
TEST(BondForces, HexMatchesReferenceGatheredClasses) {
  const pm::ModelSpec s = striped_spec(hex_spec(50 * r0, 12 * r0), 10, 50 * r0);
  EXPECT_GT(pm::build_model(s).model.classes.size(), 16u);
  check_against_reference(s, "fixed");
}

// Mixed laws: every bond with its own law in the kernel that dispatches per chunk / row.
// Hex, 3 laws in wide stripes (3 classes: chunks inside a phase and at the interfaces).
TEST(BondForces, HexMixedLawsInRegionsMatchReference) {
  check_against_reference(
      mixed_law_spec(hex_spec(60 * r0, 12 * r0), kDropWeight, kInterface, 20 * r0, 60 * r0),
      "mixed");
}
// Stripes one site wide: nearly every chunk and slot segment holds several laws.
TEST(BondForces, HexMixedLawsCheckerboardMatchesReference) {
  check_against_reference(
      mixed_law_spec(hex_spec(50 * r0, 12 * r0), kDropWeight, kInterface, r0, 50 * r0), "mixed");
}
TEST(BondForces, HexMixedLawsJitteredMatchesReference) {
  check_against_reference(jittered(mixed_law_spec(hex_spec(50 * r0, 12 * r0), kDropWeight,
                                                  kInterface, 3 * r0, 50 * r0)),
                          "mixed");
}
// The composite's four laws (3 phases, 6 classes); then 4 phases and 4 interface pairs, 8
// classes + class 0: more than the 8 register lanes, so the class tables are gathered.
TEST(BondForces, HexCompositeLawsMatchReference) {
  check_against_reference(
      mixed_law_spec(hex_spec(50 * r0, 12 * r0), kComposite, kInterface, 4 * r0, 50 * r0), "mixed");
}
TEST(BondForces, HexMixedLawsManyClassesMatchReference) {
  const std::vector<Law> four = {{7, 14}, {3, 5}, {5, 10}, {7, 13}};
  const pm::ModelSpec s =
      mixed_law_spec(hex_spec(50 * r0, 12 * r0), four, kInterface, 2 * r0, 50 * r0);
  EXPECT_GT(pm::build_model(s).model.classes.size(), 8u); // two registers per table
  check_against_reference(s, "mixed");
  check_against_reference(jittered(s), "mixed");
  // Nine phases cycling through the five compiled laws: > 16 classes, gathered tables.
  const std::vector<Law> nine = {{7, 14}, {3, 5},  {5, 10}, {7, 13}, {2, 10},
                                 {3, 5},  {7, 14}, {5, 10}, {7, 13}};
  const pm::ModelSpec g =
      mixed_law_spec(hex_spec(50 * r0, 12 * r0), nine, kInterface, 2 * r0, 50 * r0);
  EXPECT_GT(pm::build_model(g).model.classes.size(), 16u);
  check_against_reference(g, "mixed");
  check_against_reference(jittered(g), "mixed");
}
// A law without a compiled kernel among compiled ones: its bonds get square-and-multiply.
TEST(BondForces, HexLawWithoutCompiledKernelMatchesReference) {
  const std::vector<Law> laws = {{7, 14}, {4, 8}};
  check_against_reference(
      mixed_law_spec(hex_spec(50 * r0, 12 * r0), laws, kInterface, 5 * r0, 50 * r0), "runtime");
  check_against_reference(
      mixed_law_spec(hex_spec(50 * r0, 12 * r0), {{4, 8}}, kInterface, 5 * r0, 50 * r0), "runtime");
}
// BCC, two shells: 2 phases = 6 classes (permuted), 3 phases = 12 (gathered).
TEST(BondForces, BccMixedLawsMatchReference) {
  const pm::ModelSpec s = mixed_law_spec(bcc_spec(7 * r0), kDropWeight, kInterface, 3 * r0, 7 * r0);
  check_against_reference(s, "mixed");
  check_against_reference(jittered(s), "mixed");
}
TEST(BondForces, BccMixedLawsManyClassesMatchReference) {
  const pm::ModelSpec s = mixed_law_spec(bcc_spec(7 * r0), kComposite, kInterface, r0, 7 * r0);
  EXPECT_GT(pm::build_model(s).model.classes.size(), 8u); // 12 classes: two registers
  check_against_reference(s, "mixed");
  check_against_reference(jittered(s), "mixed");
  const std::vector<Law> five = {{7, 14}, {3, 5}, {5, 10}, {7, 13}, {3, 5}};
  const pm::ModelSpec g = mixed_law_spec(bcc_spec(7 * r0), five, kInterface, r0, 7 * r0);
  EXPECT_GT(pm::build_model(g).model.classes.size(), 16u); // gathered
  check_against_reference(g, "mixed");
  check_against_reference(jittered(g), "mixed");
}

TEST(BondForces, KernelNameSaysWhatRuns) {
  auto name = [](const pm::ModelSpec& s) {
    pm::BuiltModel b = pm::build_model(s);
    return std::string(pm::bond_kernel_name(b.model.classes));
  };
  const pm::ModelSpec hex = hex_spec(10 * r0, 5 * r0);
  EXPECT_EQ(name(hex), "fixed");
  EXPECT_EQ(name(mixed_law_spec(hex, {{3, 5}, {3, 5}}, {3, 5}, 2 * r0, 10 * r0)), "fixed");
  EXPECT_EQ(name(mixed_law_spec(hex, kDropWeight, kInterface, 2 * r0, 10 * r0)), "mixed");
  EXPECT_EQ(name(mixed_law_spec(hex, {{7, 14}, {4, 8}}, kInterface, 2 * r0, 10 * r0)), "runtime");
  EXPECT_EQ(name(hex_spec(10 * r0, 5 * r0, 6, 12)), "runtime");
  // Every compiled law is one of force_law.hpp's groups, and no other pair is.
  for (const pm::ExponentPair e : pm::kCompiledExponents)
    EXPECT_LT(pm::exponent_group(e.p, e.q), pm::kRuntimeGroup);
  EXPECT_EQ(pm::exponent_group(6, 12), pm::kRuntimeGroup);
}

// The mixed-law kernel's forces, break flags and fused kick do not depend on the thread
// count (each particle's sum runs over its slots in slot order whoever computes it). The
// lattice is above kMinParallelItems, so two threads really split it.
TEST(BondForces, MixedLawsBitwiseIdenticalForOneAndTwoThreads) {
  for (const bool jitter : {false, true}) {
    pm::ModelSpec s =
        mixed_law_spec(hex_spec(120 * r0, 60 * r0), kDropWeight, kInterface, 7 * r0, 120 * r0);
    if (jitter)
      s = jittered(s);
    pm::BuiltModel b = pm::build_model(s);
    b.model.classes.finalize();
    ASSERT_GT(b.state.particles.size(), pm::kMinParallelItems);
    ASSERT_STREQ(pm::bond_kernel_name(b.model.classes), "mixed");
    pm::Particles& p = b.state.particles;
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-0.05 * r0, 0.05 * r0);
    for (int d = 0; d < p.dim; ++d)
      for (auto& x : p.x[d])
        x += u(rng);
    const pm::InverseMassTable inverse_mass(b.model.motion.data(), b.model.motion.size(), p.dim);
    auto forces = [&](int threads) {
      const int before = omp_get_max_threads();
      omp_set_num_threads(threads);
      pm::Particles q = p;
      std::vector<std::uint8_t> over;
      pm::compute_bond_forces(b.state.slots, b.model.classes, q, over);
      pm::Particles qk = p;
      std::vector<std::uint8_t> over_k;
      pm::compute_bond_forces_and_kick(b.state.slots, b.model.classes, qk, over_k, inverse_mass,
                                       1e-8);
      omp_set_num_threads(before);
      return std::make_pair(std::make_pair(q, over), std::make_pair(qk, over_k));
    };
    const auto one = forces(1), two = forces(2);
    int nonzero = 0;
    for (int d = 0; d < p.dim; ++d)
      for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_EQ(one.first.first.f[d][i], two.first.first.f[d][i]) << i;
        ASSERT_EQ(one.second.first.v[d][i], two.second.first.v[d][i]) << i;
        nonzero += one.first.first.f[d][i] != 0.0;
      }
    EXPECT_GT(nonzero, int(p.size())); // the perturbed lattice is loaded
    EXPECT_EQ(one.first.second, two.first.second);
    EXPECT_EQ(one.second.second, two.second.second);
  }
}

} // namespace
