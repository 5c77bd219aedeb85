// Wave validation (validation/wave_validation.hpp): the hex2d dispersion relation against its
// closed forms and long-wave limit, the pulse spectrum against a Gaussian's, the arrival
// detector on an analytic pulse, the reflection window, a measured PM phase speed of a
// monochromatic wave against the dispersion relation, and the reduced case end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "bridge/cauchy_born.hpp"
#include "bridge/lattice_material.hpp"
#include "bridge/wave_speeds.hpp"
#include "open/open_case.hpp"
#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/run/run_plan.hpp"
#include "validation/arrival.hpp"
#include "validation/lattice_dispersion.hpp"
#include "validation/wave_validation.hpp"

namespace {

using namespace validation;
constexpr double kPi = std::numbers::pi;
constexpr double kR0 = 0.002, kK = 3.4641e8, kT = 0.002, kRho = 2700;

HexSprings springs() {
  const auto lm = bridge::make_hex_material(7, 14, kK, kR0, kT, kRho);
  return {kK, bridge::particle_mass(lm), kR0};
}

TEST(LatticeDispersion, LongWaveLimitIsTheBridgeSpeedsInEveryDirection) {
  const HexSprings s = springs();
  const auto lm = bridge::make_hex_material(7, 14, kK, kR0, kT, kRho);
  const Eigen::MatrixXd C = bridge::elastic_stiffness(lm);
  for (double angle : {0.0, kPi / 6, kPi / 4, kPi / 2}) {
    const bridge::WaveSpeeds ws =
        bridge::wave_speeds(C, kRho, Eigen::Vector3d(std::cos(angle), std::sin(angle), 0));
    EXPECT_NEAR(hex_long_wave_cL(s) / ws.longitudinal, 1, 1e-12);
    EXPECT_NEAR(hex_long_wave_cT(s) / ws.transverse_fast, 1, 1e-12);
    const SpeedRatio r = hex_speed_ratio(s, angle, 1e4 * kR0);
    EXPECT_NEAR(r.longitudinal, 1, 1e-6) << angle;
    EXPECT_NEAR(r.transverse, 1, 1e-6) << angle;
  }
}

TEST(LatticeDispersion, ClosedFormsAlongAndAcrossTheRows) {
  const HexSprings s = springs();
  const double km = s.k / s.mass, h = std::sqrt(3.0) / 2 * kR0;
  for (double lambda_r0 : {2.5, 4.0, 7.0, 12.0, 40.0}) {
    const double lambda = lambda_r0 * kR0, q = 2 * kPi / lambda;
    // Across the rows (y): a chain of rows at spacing h, both branches sin(q h/2)/(q h/2).
    const SpeedRatio y = hex_speed_ratio(s, kPi / 2, lambda);
    const double sinc = std::sin(q * h / 2) / (q * h / 2);
    EXPECT_NEAR(y.longitudinal, sinc, 1e-12) << lambda_r0;
    EXPECT_NEAR(y.transverse, sinc, 1e-12) << lambda_r0;
    // Along the rows (x): w_L^2 = 2 k/m [(1 - cos q r0) + (1 - cos(q r0/2))/2],
    // w_T^2 = 3 k/m (1 - cos(q r0/2)).
    const Branches b = hex_branches(s, q, 0);
    const double wl =
        std::sqrt(2 * km * ((1 - std::cos(q * kR0)) + (1 - std::cos(q * kR0 / 2)) / 2));
    const double wt = std::sqrt(3 * km * (1 - std::cos(q * kR0 / 2)));
    EXPECT_NEAR(b.longitudinal / wl, 1, 1e-12) << lambda_r0;
    EXPECT_NEAR(b.transverse / wt, 1, 1e-12) << lambda_r0;
  }
  // The 1 % wavelength across the rows: sin(u)/u = 0.99 with u = pi h / lambda (Newton).
  double u = 0.2;
  for (int i = 0; i < 50; ++i)
    u -= (std::sin(u) / u - 0.99) / ((u * std::cos(u) - std::sin(u)) / (u * u));
  const double expect = kPi * h / u;
  EXPECT_NEAR(wavelength_within(s, kPi / 2, true, 0.01) / expect, 1, 1e-9);
  EXPECT_NEAR(wavelength_within(s, kPi / 2, false, 0.01) / expect, 1, 1e-9);
  EXPECT_NEAR(expect / kR0, 11.09, 0.01);
  // Along the rows the transverse branch is less dispersive than the longitudinal one.
  EXPECT_LT(wavelength_within(s, 0, false, 0.01), wavelength_within(s, 0, true, 0.01));
}

TEST(LatticeDispersion, PulseSpectrumOfAGaussianMatchesErf) {
  // v = exp(-t^2 / (2 sigma^2)): |V(f)|^2 ~ exp(-(2 pi sigma f)^2), so the energy below f is
  // erf(2 pi sigma f): f50 = 0.476936 / (2 pi sigma), f99 = 1.821386 / (2 pi sigma).
  const double sigma = 1e-6;
  const auto ps = pulse_spectrum([&](double t) { return std::exp(-t * t / (2 * sigma * sigma)); },
                                 -6 * sigma, 6 * sigma);
  EXPECT_NEAR(ps.f50 * 2 * kPi * sigma / 0.476936, 1, 2e-3);
  EXPECT_NEAR(ps.f99 * 2 * kPi * sigma / 1.821386, 1, 2e-3);
  EXPECT_LT(ps.parseval_error, 1e-4);
  EXPECT_NEAR(ps.f_peak, 0, 1e-9 / sigma);
}

TEST(Arrival, HalfPeakOfADelayedSinSquaredPulse) {
  const double T = 3e-6, delay = 7.3e-6, dt = T / 37;
  std::vector<double> t, s, neg;
  for (int i = 0; i < 600; ++i) {
    t.push_back(i * dt);
    const double x = (t.back() - delay) / T;
    s.push_back(x > 0 && x < 1 ? 2.5 * std::pow(std::sin(kPi * x), 2) : 0);
    neg.push_back(-s.back());
  }
  for (double fraction : {0.5, 0.2}) {
    const double expect = delay + T / kPi * std::asin(std::sqrt(fraction));
    const Arrival a = detect_arrival(t, s, fraction, 1);
    ASSERT_TRUE(a.found && a.resolved);
    EXPECT_NEAR(a.time, expect, 3e-3 * T) << fraction;
    EXPECT_NEAR(a.peak, 2.5, 0.01);
    const Arrival b = detect_arrival(t, neg, fraction, 1); // sign follows the peak
    EXPECT_NEAR(b.time, a.time, 1e-15);
    EXPECT_LT(b.peak, 0);
  }
  // A window that closes before the peak: crossing found, but not resolved.
  const Arrival cut = detect_arrival(t, s, 0.5, delay + 0.4 * T);
  EXPECT_FALSE(cut.resolved);
  EXPECT_FALSE(detect_arrival(t, s, 0.5, delay - T).found); // nothing yet
}

TEST(Arrival, ReflectionWindowL2AndSpeedFit) {
  LoadedFace f;
  f.lo[0] = 0, f.lo[1] = 0, f.hi[0] = 0.4, f.hi[1] = 0.3;
  f.axis = 1, f.side = -1; // bottom face, pulse along +y
  const double c = 5000;
  const double p[2] = {0.2, 0.1};
  EXPECT_NEAR(reflection_window(f, p, c), std::hypot(0.1, 0.2) / c, 1e-15); // corner first
  const double q[2] = {0.2, 0.28};
  EXPECT_NEAR(reflection_window(f, q, c), std::min(0.6 - 0.28, std::hypot(0.28, 0.2)) / c, 1e-15);
  f.axis = 0, f.side = +1; // right face, pulse along -x
  const double r[2] = {0.35, 0.15};
  EXPECT_NEAR(f.depth(r), 0.05, 1e-15);
  EXPECT_NEAR(reflection_window(f, r, c), std::min(0.8 - 0.05, std::hypot(0.05, 0.15)) / c, 1e-15);

  const std::vector<double> t = {0, 1, 2, 3, 4}, a = {0, 1, 2, 1, 9}, b = {0, 1, 1, 1, 0};
  EXPECT_NEAR(relative_l2(t, a, b, 3.5), 1 / std::sqrt(3.0), 1e-15); // t = 4 outside
  EXPECT_NEAR(fit_speed({1, 2, 4}, {0.5 + 1 / 3.0, 0.5 + 2 / 3.0, 0.5 + 4 / 3.0}), 3, 1e-12);
  const auto v = interpolate({0, 2}, {0, 4}, {-1, 1, 3});
  EXPECT_DOUBLE_EQ(v[0], 0);
  EXPECT_DOUBLE_EQ(v[1], 2);
  EXPECT_DOUBLE_EQ(v[2], 4);
}

// A plate driven on its bottom row by vy = A w(t) sin(omega t) (w: a sin^2 ramp over two
// periods), omega from the lattice relation at lambda = 5 r0 across the rows, where the
// lattice is 4.8 % slower than the continuum.
std::string monochromatic_case(double omega, double amplitude, double t_end, bool step_end) {
  const double h = std::sqrt(3.0) / 2 * kR0, W = 160 * kR0, H = 56 * h + 1e-9;
  const double period = 2 * kPi / omega;
  std::ostringstream tt, vv;
  tt.precision(12), vv.precision(12);
  const int n = static_cast<int>(std::ceil(t_end / period * 24));
  for (int i = 0; i <= n; ++i) {
    const double t = t_end * i / n;
    const double ramp = t < 2 * period ? std::pow(std::sin(kPi * t / (4 * period)), 2) : 1;
    double v = amplitude * ramp * std::sin(omega * t);
    if (step_end && i == n)
      v = amplitude;
    tt << (i ? ", " : "") << t;
    vv << (i ? ", " : "") << v;
  }
  std::ostringstream s;
  s.precision(12);
  s << "[run]\nname = \"mono\"\nend_time = " << t_end
    << "\n[lattice]\nkind = \"hex2d\"\nr0 = " << kR0 << "\nthickness = " << kT
    << "\n[[phase]]\nname = \"s\"\ndensity = " << kRho
    << "\n[[bond]]\nphases = [\"s\", \"s\"]\np = 7\nq = 14\nk = " << kK
    << "\nbreak = \"never\"\n[specimen]\nphase = \"s\"\nshape = { type = \"rectangle\", lo = [0.0, "
       "0.0], hi = ["
    << W << ", " << H << "] }\n[[group]]\nname = \"face\"\nregion = { type = \"rectangle\", lo = ["
    << -kR0 << ", " << -0.1 * kR0 << "], hi = [" << W + kR0 << ", " << 0.1 * kR0
    << "] }\n[[boundary]]\ngroup = \"face\"\ntype = \"velocity\"\nvx = 0.0\nvy = { t = ["
    << tt.str() << "], value = [" << vv.str() << "] }\n";
  for (int row : {8, 12})
    s << "[[probe]]\nname = \"r" << row << "\"\ntype = \"point\"\nat = [" << W / 2 << ", "
      << row * h << "]\n";
  return s.str();
}

// Phase [rad] of s = R sin(omega t + phi) + c by least squares over [t1, t2].
double phase_of(const std::vector<double>& t, const std::vector<double>& s, double omega, double t1,
                double t2) {
  Eigen::MatrixXd A(0, 3);
  Eigen::VectorXd y(0);
  std::vector<double> rows;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t1 && t[i] <= t2) {
      A.conservativeResize(A.rows() + 1, 3);
      y.conservativeResize(y.size() + 1);
      A.row(A.rows() - 1) << std::sin(omega * t[i]), std::cos(omega * t[i]), 1;
      y(y.size() - 1) = s[i];
    }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(y);
  return std::atan2(x(1), x(0));
}

TEST(LatticeDispersion, MeasuredPhaseSpeedOfAMonochromaticWaveInTheEngine) {
  const HexSprings s = springs();
  const double h = std::sqrt(3.0) / 2 * kR0, lambda = 5 * kR0, q = 2 * kPi / lambda;
  const double cL = hex_long_wave_cL(s);
  const double c_pred = hex_speed_ratio(s, kPi / 2, lambda).longitudinal * cL;
  const double omega = c_pred * q;
  // Window: after the ramped front (group speed c_L cos(q h / 2)) and two more periods have
  // passed the far probe, before the loaded face's corners are heard at the near one.
  const double d1 = 8 * h, d2 = 12 * h, period = 2 * kPi / omega;
  const double t1 = d2 / (cL * std::cos(q * h / 2)) + 4 * period;
  const double t2 = std::hypot(d1, 80 * kR0) / cL;
  const pm::CaseFile cf =
      pm::read_case_text(monochromatic_case(omega, 0.1, t2, false), "mono.toml");
  pm::RunPlan plan = pm::make_run_plan(cf);
  const std::uint32_t i1 = plan.probes[0].particles[0], i2 = plan.probes[1].particles[0];
  const auto& P = plan.simulation->state().particles;
  ASSERT_NEAR(P.x[1][i1], d1, 1e-9);
  ASSERT_NEAR(P.x[1][i2], d2, 1e-9);
  std::vector<double> t, s1, s2;
  for (std::uint64_t k = 0; k < plan.steps; ++k) {
    plan.simulation->step();
    t.push_back(plan.simulation->state().time);
    s1.push_back(P.v[1][i1]);
    s2.push_back(P.v[1][i2]);
  }
  ASSERT_GT(t2 - t1, 6 * period);
  double dphi = phase_of(t, s1, omega, t1, t2) - phase_of(t, s2, omega, t1, t2);
  while (dphi <= 0)
    dphi += 2 * kPi;
  while (dphi > 2 * kPi)
    dphi -= 2 * kPi;
  const double c_meas = omega * (d2 - d1) / dphi;
  std::cerr << "monochromatic lambda = 5 r0: measured " << c_meas << " m/s, lattice " << c_pred
            << " m/s, continuum " << cL << " m/s\n";
  EXPECT_NEAR(c_meas / c_pred, 1, 0.005) << "measured " << c_meas << ", lattice " << c_pred;
  EXPECT_GT(1 - c_meas / cL, 0.03) << "the continuum speed " << cL << " must be clearly missed";
}

TEST(WaveValidation, RefusesACaseWithoutAPulse) {
  const double omega = 2 * kPi / 1e-6;
  auto message = [](const pm::CaseFile& cf) -> std::string {
    try {
      run_wave_validation(cf, {}, std::cerr);
    } catch (const pm::ModelError& e) {
      return e.what();
    }
    return "no error";
  };
  const pm::CaseFile zero =
      pm::read_case_text(monochromatic_case(omega, 0.0, 4e-6, false), "z.toml");
  EXPECT_NE(message(zero).find("zero at every time"), std::string::npos) << message(zero);
  const pm::CaseFile step =
      pm::read_case_text(monochromatic_case(omega, 0.1, 4e-6, true), "s.toml");
  const std::string m = message(step);
  EXPECT_NE(m.find("return to zero"), std::string::npos) << m;
  EXPECT_EQ(m.rfind("s.toml:", 0), 0u) << m; // points at the boundary's line
}

TEST(WaveValidation, ReducedCaseEndToEnd) {
  const std::filesystem::path dir = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "waves_small";
  std::filesystem::remove_all(dir);
  const pm::CaseFile cf =
      pm::open_case_file(PMFRAG_TEST_DATA_DIR "/validation/wave_pulse_small.toml");
  WaveOptions opt;
  opt.out_dir = dir.string();
  const WaveResult r = run_wave_validation(cf, opt, std::cerr);
  ASSERT_TRUE(r.has_P && r.has_S);
  ASSERT_EQ(r.probes.size(), 3u);
  EXPECT_EQ(r.face.axis, 1);
  EXPECT_EQ(r.face.side, -1);
  // sin^2 pulse of T = 4 us: the half-peak of the loading is at T/4.
  EXPECT_NEAR(r.t_ref_L, 1e-6, 1e-9);
  // Issue 8, section 4: arrivals within 2 % of the analytic speeds in PM and FEM.
  EXPECT_NEAR(r.pm_fit_L / r.c_L, 1, 0.02);
  EXPECT_NEAR(r.fem_fit_L / r.c_L, 1, 0.02);
  EXPECT_NEAR(r.pm_fit_T / r.c_T, 1, 0.02);
  EXPECT_NEAR(r.fem_fit_T / r.c_T, 1, 0.02);
  for (const ProbeHistory& h : r.probes) {
    EXPECT_LT(h.particle_offset, 1e-9) << h.name; // the probes sit on lattice sites
    ASSERT_TRUE(h.pm_P.arrival.resolved && h.fem_P.arrival.resolved) << h.name;
    ASSERT_TRUE(h.pm_S.arrival.resolved && h.fem_S.arrival.resolved) << h.name;
    EXPECT_NEAR(h.pm_P.speed / r.c_L, 1, 0.02) << h.name;
    EXPECT_NEAR(h.fem_P.speed / r.c_L, 1, 0.02) << h.name;
    EXPECT_NEAR(h.pm_S.speed / r.c_T, 1, 0.02) << h.name;
    EXPECT_NEAR(h.fem_S.speed / r.c_T, 1, 0.02) << h.name;
    EXPECT_LT(h.l2_L, opt.l2_tolerance) << h.name;
    ASSERT_TRUE(h.l2_T_valid);
    EXPECT_LT(h.l2_T, opt.l2_tolerance) << h.name;
    // The window is the reflection from the geometry: the corners here.
    EXPECT_NEAR(h.window_end, std::hypot(h.depth, 60 * kR0) / r.c_L, 1e-12);
  }
  // The P pulse is non-dispersive in the lattice (99 % energy above the 1 % wavelength).
  EXPECT_GT(r.dispersion.lambda99_L, r.dispersion.lambda_1pct_L);

  // summary.json: kind, checks (all passing), the series files.
  std::ifstream f(dir / "summary.json");
  ASSERT_TRUE(f.good());
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j.at("kind"), "wave_validation");
  ASSERT_EQ(j.at("checks").size(), r.record.checks.size());
  EXPECT_GE(j.at("checks").size(), 4u + 3 * 6);
  for (const auto& c : j.at("checks"))
    EXPECT_TRUE(c.at("pass").get<bool>()) << c.at("quantity");
  EXPECT_EQ(j.at("series").size(), 3u * 2 + 2);
  for (const auto& s : j.at("series")) {
    EXPECT_EQ(s.at("group"), "waves");
    EXPECT_TRUE(std::filesystem::exists(dir / s.at("file").get<std::string>()));
  }
  EXPECT_FALSE(j.at("limits").empty());
  std::ifstream d(dir / "dispersion.csv");
  std::string header;
  std::getline(d, header);
  EXPECT_EQ(header, "wavelength_r0,c_L_lattice/c_L,c_T_lattice/c_T");
  std::ifstream w(dir / "waves_y24_L.csv");
  std::getline(w, header);
  EXPECT_EQ(header, "t,pm,fem");
}

} // namespace
