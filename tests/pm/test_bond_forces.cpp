// The bond kernel against a plain per-bond reference (PowerLaw::force through the slot API),
// on perturbed lattices with mixed bond classes, broken bonds and the fused half-kick.
#include <gtest/gtest.h>

#include <cstdio>

#include <random>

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

void check_against_reference(const pm::ModelSpec& spec) {
  pm::BuiltModel b = pm::build_model(spec);
  b.model.classes.finalize();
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
      for (int d = 0; d < p.dim; ++d)
        ref[d] += t.classes[c].law.force(r) / r * e[d];
      if (r > t.classes[c].break_length)
        over_ref[i / pm::kBlock] = 1;
      scale = std::max(scale, std::abs(t.classes[c].law.force(r)));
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

} // namespace
