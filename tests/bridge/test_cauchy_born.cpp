// Cauchy-Born constants: closed forms, and agreement with pm's own energy of a strained
// specimen (pm::build_model + pm::bond_energy) to 1e-6 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bridge/cauchy_born.hpp"
#include "bridge/elastic_constants.hpp"
#include "bridge/voigt.hpp"
#include "bridge_test_support.hpp"
#include "pm/bond_forces.hpp"
#include "pm/shapes.hpp"

namespace {

using bridge::voigt_pair;
using bridge::voigt_size;

TEST(CauchyBorn, HexClosedForms) {
  const auto m = bt::hex();
  const Eigen::MatrixXd C2 = bridge::elastic_stiffness_2d(m);
  const double lm = std::sqrt(3.0) * bt::k / 4; // lambda = mu per unit thickness [N/m]
  EXPECT_NEAR(C2(0, 0) / (3 * lm), 1.0, 1e-14);
  EXPECT_NEAR(C2(1, 1) / (3 * lm), 1.0, 1e-14);
  EXPECT_NEAR(C2(0, 1) / lm, 1.0, 1e-14);
  EXPECT_NEAR(C2(2, 2) / lm, 1.0, 1e-14);
  EXPECT_NEAR(std::abs(C2(0, 2)) + std::abs(C2(1, 2)), 0.0, 1e-6 * lm);
  const bridge::PlateConstants c = bridge::plate_constants(bridge::elastic_stiffness(m));
  const double t = m.thickness;
  EXPECT_NEAR(c.E / (2 * bt::k / (std::sqrt(3.0) * t)), 1.0, 1e-14);
  EXPECT_NEAR(c.E, 50e9, 1e-3);
  EXPECT_NEAR(c.nu, 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(c.mu / (std::sqrt(3.0) * bt::k / (4 * t)), 1.0, 1e-14);
  EXPECT_NEAR(c.bulk / (2 * c.mu), 1.0, 1e-14);
  EXPECT_NEAR(c.E_plane_strain / (5 * std::sqrt(3.0) * bt::k / (8 * t)), 1.0, 1e-14);
  EXPECT_NEAR(c.nu_plane_strain, 0.25, 1e-14);
  EXPECT_LT(c.anisotropy, 1e-14);
}

TEST(CauchyBorn, HexIsIsotropic) {
  const Eigen::MatrixXd C = bridge::elastic_stiffness(bt::hex());
  const double E = bridge::plate_constants(C).E;
  for (double th = 0; th < M_PI; th += 0.1)
    EXPECT_NEAR(bridge::directional_young(C, {std::cos(th), std::sin(th), 0}) / E, 1.0, 1e-13);
}

TEST(CauchyBorn, BccClosedForms) {
  const double ratio = 0.5;
  const auto m = bt::bcc(ratio);
  const bridge::CubicConstants c = bridge::cubic_constants(bridge::elastic_stiffness(m));
  const double k1 = bt::k, k2 = ratio * bt::k, r0 = bt::r0;
  const double c1 = k1 / (std::sqrt(3.0) * r0);
  EXPECT_NEAR(c.C11 / (c1 + std::sqrt(3.0) * k2 / r0), 1.0, 1e-14);
  EXPECT_NEAR(c.C12 / c1, 1.0, 1e-14);
  EXPECT_NEAR(c.C44 / c1, 1.0, 1e-14); // Cauchy relation C12 = C44
  EXPECT_NEAR(c.zener, 2 * k1 / (3 * k2), 1e-13);
  EXPECT_NEAR(c.bulk, (c.C11 + 2 * c.C12) / 3, 1e-3);
  EXPECT_NEAR(c.nu100, 1 / (2 + 3 * ratio), 1e-14);
  EXPECT_NEAR(c.E100 / (9 * ratio * (1 + ratio) * c1 / (2 + 3 * ratio)), 1.0, 1e-13);
  EXPECT_TRUE(c.stable);
  // Cubic symmetry of the full tensor.
  const Eigen::MatrixXd C = bridge::elastic_stiffness(m);
  for (int I = 0; I < 6; ++I)
    for (int J = 0; J < 6; ++J) {
      double expect = 0;
      if (I < 3 && J < 3)
        expect = I == J ? c.C11 : c.C12;
      if (I >= 3 && I == J)
        expect = c.C44;
      EXPECT_NEAR(C(I, J), expect, 1e-12 * c.C11) << I << "," << J;
    }
  // k2 = 2/3 k1 is isotropic.
  const auto iso = bridge::cubic_constants(bridge::elastic_stiffness(bt::bcc(2.0 / 3.0)));
  EXPECT_NEAR(iso.zener, 1.0, 1e-13);
  EXPECT_NEAR(iso.nu100, 0.25, 1e-14);
  EXPECT_NEAR(iso.E111 / iso.E100, 1.0, 1e-12);
}

TEST(CauchyBorn, BccDirectionalModuli) {
  const auto c = bridge::cubic_constants(bridge::elastic_stiffness(bt::bcc(0.3)));
  // 1/E(n) = S11 - 2 (S11 - S12 - S44/2)(n1^2 n2^2 + n2^2 n3^2 + n3^2 n1^2).
  const double d = c.C11 - c.C12, s = c.C11 + 2 * c.C12;
  const double S11 = (c.C11 + c.C12) / (d * s), S12 = -c.C12 / (d * s), S44 = 1 / c.C44;
  const double S0 = S11 - S12 - 0.5 * S44;
  EXPECT_NEAR(c.E100 * S11, 1.0, 1e-13);
  EXPECT_NEAR(c.E110 * (S11 - 2 * S0 * 0.25), 1.0, 1e-12);
  EXPECT_NEAR(c.E111 * (S11 - 2 * S0 / 3), 1.0, 1e-12);
  EXPECT_NEAR(c.shear_voigt, (d + 3 * c.C44) / 5, 1e-3);
}

TEST(CauchyBorn, NearestOnlyBccIsReportedUnstable) {
  const auto m = bridge::make_bcc_nearest_material(7, 14, bt::k, bt::r0, bt::rho);
  const bridge::CubicConstants c = bridge::cubic_constants(bridge::elastic_stiffness(m));
  EXPECT_NEAR(c.C11 / c.C12, 1.0, 1e-14);
  EXPECT_NEAR(c.C44 / c.C12, 1.0, 1e-14);
  EXPECT_FALSE(c.stable);
  EXPECT_NE(c.stability.find("C11 - C12"), std::string::npos) << c.stability;
  EXPECT_NE(c.stability.find("C' = (C11 - C12)/2 = 0"), std::string::npos) << c.stability;
  EXPECT_TRUE(std::isinf(c.zener));
  EXPECT_DOUBLE_EQ(c.E110, 0.0);
}

TEST(CauchyBorn, NoPreStressAtRest) {
  for (const auto& m : {bt::hex(), bt::bcc(0.5, 7, 14, 3, 5)}) {
    const auto st = bridge::cauchy_born(bridge::make_bond_sum(m), Eigen::Matrix3d::Zero());
    // Round-off of F(r0) = -G/r0^p + H/r0^q only: relative to the stiffness scale.
    EXPECT_LT(st.stress.norm(), 1e-14 * st.tangent.norm());
    EXPECT_NEAR(st.energy_density, 0.0, 1e-12);
  }
}

// At a finite strain the stress is dW/dE and the tangent dS/dE (this exercises the
// pre-stress term F/r, which vanishes at rest).
TEST(CauchyBorn, StressAndTangentAreDerivativesAtFiniteStrain) {
  for (const auto& m : {bt::hex(5, 10), bt::bcc(0.4, 7, 14, 5, 10)}) {
    const auto sum = bridge::make_bond_sum(m);
    const int dim = sum.dim, n = voigt_size(dim);
    Eigen::VectorXd g0(n);
    for (int I = 0; I < n; ++I)
      g0[I] = 0.01 * (I + 1) * (I % 2 ? -1 : 1);
    const auto st = bridge::cauchy_born(sum, bridge::strain_from_voigt(dim, g0));
    EXPECT_GT(st.stress.norm(), 1e6);
    const double h = 1e-6;
    for (int J = 0; J < n; ++J) {
      Eigen::VectorXd gp = g0, gm = g0;
      gp[J] += h;
      gm[J] -= h;
      const auto sp = bridge::cauchy_born(sum, bridge::strain_from_voigt(dim, gp));
      const auto sm = bridge::cauchy_born(sum, bridge::strain_from_voigt(dim, gm));
      const double dW = (sp.energy_density - sm.energy_density) / (2 * h);
      EXPECT_NEAR(dW, st.stress[J], 1e-6 * st.stress.norm());
      const Eigen::VectorXd dS = (sp.stress - sm.stress) / (2 * h);
      EXPECT_LT((dS - st.tangent.col(J)).norm(), 1e-6 * st.tangent.norm()) << "column " << J;
    }
  }
}

// ---- Agreement with the engine's numerics -------------------------------------------------

// Energy per interior site [J] of the specimen under the affine map x = (I + eps) X, from
// pm::bond_energy: with A the bonds touching an interior site and B those with both ends
// interior, sum over interior sites of half their bond energies is (E_A + E_B) / 2.
struct StrainedSpecimen {
  pm::BuiltModel built;
  std::vector<char> interior;
  std::size_t n_interior = 0;
  pm::BondSlots slots_a, slots_b;

  StrainedSpecimen(const bridge::LatticeMaterial& m, double edge, double margin) {
    const int dim = pm::lattice_dim(m.lattice);
    built = pm::build_model(bridge::single_phase_model_spec(
        m, pm::make_box(dim, {0, 0, 0}, {edge, edge, dim == 3 ? edge : 0.0})));
    built.model.classes.finalize();
    const pm::Particles& p = built.state.particles;
    interior.assign(p.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool in = true;
      for (int d = 0; d < dim; ++d)
        in = in && p.x[d][i] > margin && p.x[d][i] < edge - margin;
      interior[i] = in;
      n_interior += in;
    }
    slots_a = slots_b = built.state.slots;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = 0; k < slots_a.stride; ++k) {
        const std::size_t s = slots_a.slot(i, k);
        const std::size_t j = slots_a.neighbour[s];
        if (!(interior[i] || interior[j]))
          slots_a.bond_class[s] = 0;
        if (!(interior[i] && interior[j]))
          slots_b.bond_class[s] = 0;
      }
  }
  double energy_per_site(const Eigen::Matrix3d& eps) const {
    pm::Particles moved = built.state.particles;
    const pm::Particles& p = built.state.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector3d X(p.x[0][i], p.x[1][i], p.dim == 3 ? p.x[2][i] : 0.0);
      const Eigen::Vector3d x = X + eps * X;
      for (int d = 0; d < p.dim; ++d)
        moved.x[d][i] = x[d];
    }
    const double ea = pm::bond_energy(slots_a, built.model.classes, moved);
    const double eb = pm::bond_energy(slots_b, built.model.classes, moved);
    return 0.5 * (ea + eb) / double(n_interior);
  }
};

// Second derivative along the strain direction A (engineering Voigt), fourth-order central
// differences with step h.
double second_derivative(const StrainedSpecimen& s, int dim, const Eigen::VectorXd& A, double h,
                         double volume) {
  auto W = [&](double x) {
    return s.energy_per_site(bridge::strain_from_voigt(dim, x * A)) / volume;
  };
  return (-W(2 * h) + 16 * W(h) - 30 * W(0) + 16 * W(-h) - W(-2 * h)) / (12 * h * h);
}

double max_relative_error(const bridge::LatticeMaterial& m, double edge) {
  const int dim = pm::lattice_dim(m.lattice), n = voigt_size(dim);
  const StrainedSpecimen s(m, edge, 2.6 * bt::r0);
  EXPECT_GT(s.n_interior, 20u);
  const Eigen::MatrixXd C = bridge::elastic_stiffness(m);
  const double V = bridge::site_volume(m), h = 1e-3;
  Eigen::MatrixXd num(n, n);
  std::vector<double> diag(n);
  for (int I = 0; I < n; ++I) {
    diag[I] = second_derivative(s, dim, Eigen::VectorXd::Unit(n, I), h, V);
    num(I, I) = diag[I];
  }
  for (int I = 0; I < n; ++I)
    for (int J = I + 1; J < n; ++J) {
      const Eigen::VectorXd A = Eigen::VectorXd::Unit(n, I) + Eigen::VectorXd::Unit(n, J);
      num(I, J) = num(J, I) = 0.5 * (second_derivative(s, dim, A, h, V) - diag[I] - diag[J]);
    }
  // Relative error of every non-zero entry, and of the zero entries against C's scale.
  double worst = 0;
  for (int I = 0; I < n; ++I)
    for (int J = 0; J < n; ++J) {
      const double ref = std::abs(C(I, J)) > 1e-9 * C.norm() ? std::abs(C(I, J)) : C.norm();
      worst = std::max(worst, std::abs(num(I, J) - C(I, J)) / ref);
    }
  std::printf("%s: %zu interior sites, max relative error of C (numeric vs Cauchy-Born) %.3e\n",
              pm::to_string(m.lattice).c_str(), s.n_interior, worst);
  return worst;
}

TEST(CauchyBorn, MatchesEngineEnergyHex) {
  EXPECT_LT(max_relative_error(bt::hex(7, 14), 12 * bt::r0), 1e-6);
  EXPECT_LT(max_relative_error(bt::hex(3, 5), 12 * bt::r0), 1e-6);
}

TEST(CauchyBorn, MatchesEngineEnergyBcc) {
  EXPECT_LT(max_relative_error(bt::bcc(0.5, 7, 14, 5, 10), 8 * bt::r0), 1e-6);
}

} // namespace

namespace {

// The trends the sweep reports: at fixed G, E ~ r0^-(p+2) (k ~ G / r0^(p+1), t = r0); at a
// fixed well depth U0, k = U0 (p-1)(q-1) / r0^2.
TEST(CauchyBorn, SweepTrends) {
  const double G = bt::k * std::pow(bt::r0, 8) / 7.0;
  auto E_at = [&](double r0) {
    bridge::LatticeMaterial m = bridge::make_hex_material(7, 14, 1.0, r0, r0, bt::rho);
    m.bond.nearest.k.reset();
    m.bond.nearest.G = G;
    return bridge::plate_constants(bridge::elastic_stiffness(m)).E;
  };
  EXPECT_NEAR(E_at(2 * bt::r0) / E_at(bt::r0), std::pow(2.0, -9), 1e-15);
  EXPECT_NEAR(E_at(bt::r0) / 50e9, 1.0, 1e-13);
  const auto m = bt::hex(3, 5);
  const double U0 = bridge::resolve_shells(m)[0].law.well_depth();
  EXPECT_NEAR(U0 / (bt::k * bt::r0 * bt::r0 / (2.0 * 4.0)), 1.0, 1e-13);
}

} // namespace
