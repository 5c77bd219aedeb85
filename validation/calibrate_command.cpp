#include "validation/calibrate_command.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bridge/forward_report.hpp"
#include "bridge/fracture_energy.hpp"
#include "bridge/strength.hpp"
#include "fem_reference/elastic_model.hpp"
#include "open/open_case.hpp"
#include "pm/errors.hpp"
#include "pm/run/option_values.hpp"
#include "pm/run/threads.hpp"
#include "validation/calibration_output.hpp"
#include "validation/dynamic_check.hpp"
#include "validation/elastic_test.hpp"
#include "validation/fem_comparison.hpp"
#include "validation/strength_calibration.hpp"

namespace validation {

namespace {

const char* axis_name(int a) {
  return a == 0 ? "x" : (a == 1 ? "y" : "z");
}

std::string fmt(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

ElasticSpecimen specimen(const bridge::LatticeMaterial& m, const ElasticSettings& el,
                         double size_r0 = 0) {
  ElasticSpecimen s;
  s.material = m;
  s.width_r0 = size_r0 > 0 ? size_r0 : el.width_r0;
  s.height_r0 = size_r0 > 0 ? size_r0 : el.height_r0;
  s.depth_r0 = size_r0 > 0 ? size_r0 : el.depth_r0;
  s.axis = el.axis;
  s.strain = el.strain;
  return s;
}

// Attributes of one virtual test.
H5Group test_group(const std::string& path, const ElasticTestResult& t) {
  H5Group g;
  g.path = path;
  g.strings = {{"lattice", pm::to_string(t.spec.material.lattice)},
               {"axis", axis_name(t.spec.axis)},
               {"solver", t.solve.solver}};
  g.numbers = {
      {"width_r0", t.spec.width_r0},
      {"height_r0", t.spec.height_r0},
      {"depth_r0", t.dim == 3 ? (t.spec.depth_r0 > 0 ? t.spec.depth_r0 : t.spec.width_r0) : 0.0},
      {"particles", double(t.particles)},
      {"strain", t.spec.strain},
      {"grip_length", t.grip_length},
      {"area", t.area},
      {"reaction_lo", t.F_lo},
      {"reaction_hi", t.F_hi},
      {"reaction", t.F},
      {"E_eff", t.E_eff},
      {"nu_eff", t.nu_eff},
      {"E_energy", t.E_energy},
      {"E_bridge", t.E_bridge},
      {"nu_bridge", t.nu_bridge},
      {"newton_iterations", double(t.solve.iterations)},
      {"residual", t.solve.residual},
      {"reaction_norm", t.solve.reaction_norm},
      {"solve_wall_s", t.solve.wall_s}};
  g.data.push_back({"nominal_extent", {3}, {t.nominal[0], t.nominal[1], t.nominal[2]}});
  g.data.push_back(
      {"newton_residuals", {t.solve.residual_history.size()}, t.solve.residual_history});
  return g;
}

// Positions and both displacement fields of a compared test, into the group and a CSV.
void add_fields(H5Group& g, const ElasticTestResult& t, const FemComparison& c,
                const std::string& csv_path) {
  const std::size_t n = t.particles, dim = std::size_t(t.dim);
  std::vector<double> pos(n * dim), upm(n * dim), ufem(n * dim);
  std::vector<std::vector<double>> rows;
  rows.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> row;
    double dd = 0;
    for (std::size_t d = 0; d < dim; ++d) {
      pos[dim * i + d] = t.X[dim * i + d];
      upm[dim * i + d] = c.u_pm[i][d];
      ufem[dim * i + d] = c.u_fem[i][d];
      row.push_back(t.X[dim * i + d]);
    }
    for (std::size_t d = 0; d < dim; ++d)
      row.push_back(c.u_pm[i][d]);
    for (std::size_t d = 0; d < dim; ++d)
      row.push_back(c.u_fem[i][d]);
    for (std::size_t d = 0; d < dim; ++d) {
      const double diff = c.u_pm[i][d] - c.u_fem[i][d];
      row.push_back(diff);
      dd += diff * diff;
    }
    row.push_back(std::sqrt(dd));
    rows.push_back(std::move(row));
  }
  g.data.push_back({"position", {n, dim}, pos});
  g.data.push_back({"u_pm", {n, dim}, upm});
  g.data.push_back({"u_fem", {n, dim}, ufem});
  g.numbers.insert(g.numbers.end(), {{"F_fem", c.F_fem},
                                     {"E_fit", c.E_fit},
                                     {"E_fem_input", c.E_in},
                                     {"nu_fem_input", c.nu_in},
                                     {"boundary_layer", c.boundary_layer},
                                     {"l2_all", c.all.l2},
                                     {"max_all", c.all.max},
                                     {"l2_interior", c.interior.l2},
                                     {"max_interior", c.interior.max},
                                     {"interior_points", double(c.interior.points)},
                                     {"fem_cells", double(c.cells)},
                                     {"fem_dofs", double(c.dofs)},
                                     {"fem_wall_s", c.wall_s}});
  g.strings.push_back({"fem_material", c.material});
  g.strings.push_back({"fem_solver", c.solver});
  std::vector<std::string> header;
  const char* xyz[3] = {"x", "y", "z"};
  for (std::size_t d = 0; d < dim; ++d)
    header.push_back(xyz[d]);
  for (const char* f : {"u_pm_", "u_fem_", "diff_"})
    for (std::size_t d = 0; d < dim; ++d)
      header.push_back(std::string(f) + xyz[d]);
  header.push_back("diff_norm");
  write_csv(csv_path, header, rows);
}

void log_test(std::ostream& log, const std::string& label, const ElasticTestResult& t) {
  log << "  " << label << ": " << t.particles << " particles, E_eff = " << fmt(t.E_eff)
      << " Pa (E_eff / E_bridge = " << fmt(t.E_eff / t.E_bridge, 7)
      << "), nu_eff = " << fmt(t.nu_eff, 5) << ", Newton " << t.solve.iterations << " (|R| "
      << fmt(t.solve.residual, 3) << " N of " << fmt(t.solve.reaction_norm, 3) << " N), "
      << fmt(t.solve.wall_s, 3) << " s\n";
}

Check plain_check(std::string quantity, double value, double tolerance, std::string note) {
  Check c;
  c.quantity = std::move(quantity);
  c.value = value;
  c.reference = 0;
  c.unit = "-";
  c.error = value;
  c.tolerance = tolerance;
  c.pass = value <= tolerance;
  c.note = std::move(note);
  return c;
}

void fem_checks(ReportRecord& rec, const std::string& label, const ElasticTestResult& t,
                const FemComparison& c, double layer_r0) {
  rec.checks.push_back(plain_check(label + "PM-FEM displacement, relative L2 (all particles)",
                                   c.all.l2, 0.02,
                                   "sqrt(sum |u_pm - u_fem|^2 / sum |u_fem|^2) at the particles"));
  if (c.interior.points > 0)
    rec.checks.push_back(plain_check(label + "PM-FEM displacement, relative L2 (beyond " +
                                         fmt(layer_r0, 3) + " r0 of the faces)",
                                     c.interior.l2, 0.02,
                                     fmt(double(c.interior.points), 8) + " particles"));
  else
    rec.notes.push_back(label + "no particle lies beyond " + fmt(layer_r0, 3) +
                        " r0 of the faces: no interior PM-FEM error");
  rec.checks.push_back(relative_check(label + "E fitted to the PM reaction (FEM) vs E_eff", c.E_fit,
                                      t.E_eff, "Pa", 1e-3,
                                      "E_fit = E_in F_pm / F_fem; the FEM box is the nominal "
                                      "specimen, so it must equal E_eff"));
}

void prepare_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw pm::OutputError("cannot create the output directory " + dir);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

ReportRecord run_spec_calibration(const CalibrationSpec& spec, const CalibrateOptions& options,
                                  std::ostream& log) {
  const auto t_start = std::chrono::steady_clock::now();
  prepare_dir(options.out_dir);
  const auto file = [&](const std::string& name) {
    return (std::filesystem::path(options.out_dir) / name).string();
  };
  ReportRecord rec;
  rec.kind = "calibration";
  rec.title = "Calibration of " + spec.name + " (" + pm::to_string(spec.target.lattice) + ")";
  rec.input_file = spec.path;
  rec.input_text = spec.text;
  std::vector<H5Group> groups;

  // 1. The bridge's four-condition calibration.
  bridge::Calibration cal;
  try {
    cal = bridge::calibrate(spec.target);
  } catch (const std::invalid_argument& e) {
    throw pm::CaseError(spec.path + ": [target]: " + e.what());
  }
  const bridge::LatticeMaterial& mat = cal.material;
  const double E_bridge = bridge::young_modulus(mat), nu_bridge = bridge::poisson_ratio(mat);
  const double sigma_bridge = bridge::tensile_strength(mat).tensile_strength;
  {
    std::ostringstream bond;
    bridge::write_bond_toml(mat, bond);
    rec.result_toml = bond.str();
    std::ofstream out(file("calibrated_bond.toml"));
    out << "# " << spec.name << ": calibrated by pmfrag calibrate from " << spec.path << "\n"
        << rec.result_toml;
    if (!out)
      throw pm::OutputError("cannot write " + file("calibrated_bond.toml"));
  }
  log << "calibrate " << spec.name << ": k = " << fmt(cal.k) << " N/m";
  if (cal.k_next > 0)
    log << ", k_next = " << fmt(cal.k_next) << " N/m";
  log << ", critical stretch " << fmt(mat.bond.critical_stretch) << " (ideal strength "
      << fmt(cal.ideal_strength) << " Pa)\n";
  for (const std::string& n : cal.notes)
    rec.notes.push_back("bridge: " + n);
  rec.checks.push_back(relative_check("bridge E of the calibrated bond vs target E", E_bridge,
                                      spec.target.E, "Pa", 1e-9));
  rec.checks.push_back(relative_check("bridge tensile strength vs target sigma_t", sigma_bridge,
                                      spec.target.sigma_t, "Pa", 1e-6));
  {
    const pm::PowerLaw law = pm::resolve_shell_law(mat.bond.nearest, mat.r0);
    H5Group g;
    g.path = "bond";
    g.numbers = {{"k", cal.k},
                 {"k_next", cal.k_next},
                 {"G", law.G},
                 {"H", law.H},
                 {"p", double(law.p)},
                 {"q", double(law.q)},
                 {"r0", mat.r0},
                 {"thickness", mat.thickness},
                 {"density", mat.density},
                 {"critical_stretch", mat.bond.critical_stretch},
                 {"ideal_strength", cal.ideal_strength},
                 {"E_bridge", E_bridge},
                 {"nu_bridge", nu_bridge},
                 {"sigma_t_bridge", sigma_bridge}};
    g.strings = {{"toml", rec.result_toml}};
    groups.push_back(g);
    H5Group tg;
    tg.path = "target";
    tg.numbers = {{"E", spec.target.E},
                  {"sigma_t", spec.target.sigma_t},
                  {"density", spec.target.density},
                  {"r0", spec.target.r0},
                  {"thickness", spec.target.thickness},
                  {"p", double(spec.target.p)},
                  {"q", double(spec.target.q)}};
    if (spec.nu)
      tg.numbers.push_back({"nu", *spec.nu});
    if (spec.G_c)
      tg.numbers.push_back({"G_c", *spec.G_c});
    if (spec.K_IC)
      tg.numbers.push_back({"K_IC", *spec.K_IC});
    groups.push_back(tg);
  }

  // 2. The virtual elastic test and its FEM twin.
  const ElasticSettings& el = spec.elastic;
  const std::string ax = axis_name(el.axis);
  const ElasticTestResult base = run_elastic_test(specimen(mat, el));
  log_test(log, "elastic test", base);
  FemOptions fo;
  fo.cells_per_r0 = el.fem_cells_per_r0;
  const FemComparison cmp = compare_with_fem(base, el.boundary_layer_r0 * mat.r0, fo);
  log << "  FEM (" << cmp.material << "): F_fem = " << fmt(cmp.F_fem)
      << " N, E_fit = " << fmt(cmp.E_fit) << " Pa; PM-FEM L2 " << fmt(cmp.all.l2, 4) << " (beyond "
      << el.boundary_layer_r0 << " r0: " << fmt(cmp.interior.l2, 4) << "), max "
      << fmt(cmp.all.max, 4) << " (" << fmt(cmp.interior.max, 4) << "), " << fmt(cmp.wall_s, 3)
      << " s\n";
  {
    H5Group g = test_group("tests/elastic", base);
    add_fields(g, base, cmp, file("displacements.csv"));
    groups.push_back(std::move(g));
  }
  fem_checks(rec, "", base, cmp, el.boundary_layer_r0);
  rec.checks.push_back(relative_check("nu_eff (middle half, " + ax + " test) vs bridge nu",
                                      base.nu_eff, nu_bridge, "-", 0.02));
  rec.fields.push_back({"displacements",
                        "PM and FEM displacement along " + ax + " and |difference|",
                        "displacements.csv",
                        {std::string("u_pm_") + ax, std::string("u_fem_") + ax, "diff_norm"},
                        "m",
                        "elastic"});
  rec.files.push_back("displacements.csv");

  // 2b. The slow dynamic cross-check (hex2d, a 16 r0 specimen across the rows).
  if (mat.lattice == pm::LatticeKind::Hex2D) {
    const DynamicCheck d = dynamic_elastic_check(mat, 16, el.strain);
    log << "  dynamic cross-check (16 r0, " << d.particles << " particles, " << d.steps
        << " steps): <F> = " << fmt(d.F_mean) << " N (std " << fmt(d.F_std, 3)
        << " N), E_dyn / E_static = " << fmt(d.E_dyn / d.E_static, 6) << ", " << fmt(d.wall_s, 3)
        << " s\n";
    rec.checks.push_back(relative_check(
        "E from a slow dynamic run (16 r0, y) vs the static test", d.E_dyn, d.E_static, "Pa", 0.005,
        "pm::make_run_plan + Simulation::step: bottom row held in y, top row v_y a triangle over "
        "8 T1 (T1 = 2L/c), held 8 T1; reaction averaged from 1 T1 after the ramp"));
    H5Group g;
    g.path = "tests/dynamic";
    g.numbers = {{"size_r0", d.size_r0},
                 {"strain", d.strain},
                 {"particles", double(d.particles)},
                 {"dt", d.dt},
                 {"period", d.period},
                 {"ramp_time", d.ramp_time},
                 {"end_time", d.end_time},
                 {"steps", double(d.steps)},
                 {"F_mean", d.F_mean},
                 {"F_std", d.F_std},
                 {"E_dyn", d.E_dyn},
                 {"E_static", d.E_static},
                 {"wall_s", d.wall_s}};
    g.strings = {{"case", d.case_text}};
    groups.push_back(g);
  }

  // 3. Size sweep: E_eff -> E_bridge as the free surfaces matter less.
  if (!spec.sweep.sizes_r0.empty()) {
    std::vector<std::vector<double>> rows;
    std::vector<double> sizes, ratio;
    log << "size sweep (" << ax << "):\n";
    for (std::size_t k = 0; k < spec.sweep.sizes_r0.size(); ++k) {
      const double s = spec.sweep.sizes_r0[k];
      const ElasticTestResult t = run_elastic_test(specimen(mat, el, s));
      log_test(log, fmt(s, 4) + " r0", t);
      rows.push_back({s, double(t.particles), t.E_eff, t.E_bridge, t.E_eff / t.E_bridge, t.nu_eff,
                      double(t.solve.iterations), t.solve.wall_s});
      sizes.push_back(s);
      ratio.push_back(t.E_eff / t.E_bridge);
      groups.push_back(test_group("tests/size_" + std::to_string(k), t));
    }
    write_csv(
        file("size_sweep.csv"),
        {"size_r0", "particles", "E_eff", "E_bridge", "E_ratio", "nu_eff", "newton", "wall_s"},
        rows);
    rec.files.push_back("size_sweep.csv");
    rec.series.push_back({"size_sweep",
                          "E_eff / E_bridge against specimen size",
                          "size_sweep.csv",
                          "size_r0",
                          {"E_ratio"},
                          "specimen size [r0]",
                          "E_eff / E_bridge",
                          true,
                          false,
                          "sweeps"});
    std::size_t big = 0;
    for (std::size_t k = 1; k < sizes.size(); ++k)
      if (sizes[k] > sizes[big])
        big = k;
    rec.checks.push_back(relative_check(
        "E_eff " + fmt(sizes[big], 4) + " r0 (" + ax + ") vs bridge", ratio[big] * E_bridge,
        E_bridge, "Pa", 0.005, "largest specimen of the size sweep"));
    if (sizes.size() >= 2) {
      // E(n) = E_inf (1 - c/n): extrapolate from the two largest sizes.
      std::vector<std::size_t> idx(sizes.size());
      for (std::size_t k = 0; k < idx.size(); ++k)
        idx[k] = k;
      std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return sizes[a] < sizes[b]; });
      const std::size_t i1 = idx[idx.size() - 2], i2 = idx.back();
      const double r_inf =
          (sizes[i2] * ratio[i2] - sizes[i1] * ratio[i1]) / (sizes[i2] - sizes[i1]);
      rec.checks.push_back(
          relative_check("E_eff extrapolated to infinite size (1/n, " + fmt(sizes[i1], 4) +
                             " and " + fmt(sizes[i2], 4) + " r0) vs bridge",
                         r_inf * E_bridge, E_bridge, "Pa", 0.005, "E(n) = E_inf (1 - c/n)"));
      bool monotone = true;
      for (std::size_t k = 1; k < idx.size(); ++k)
        monotone = monotone && std::abs(ratio[idx[k]] - 1) <= std::abs(ratio[idx[k - 1]] - 1);
      rec.notes.push_back(std::string("size sweep: |E_eff / E_bridge - 1| ") +
                          (monotone ? "falls monotonically" : "does NOT fall monotonically") +
                          " with size; extrapolated E_inf / E_bridge = " + fmt(r_inf, 6));
    }
  }

  // 4. (p, q) sweep at the same targets: k (hence the linear E) does not depend on (p, q),
  // the curvature of the law does; differences are O(strain).
  if (!spec.sweep.pq.empty()) {
    std::vector<std::vector<double>> rows;
    log << "(p, q) sweep:\n";
    for (const auto& [p, q] : spec.sweep.pq) {
      bridge::CalibrationTarget tg = spec.target;
      tg.p = p;
      tg.q = q;
      try {
        const bridge::Calibration c = bridge::calibrate(tg);
        const ElasticTestResult t = run_elastic_test(specimen(c.material, el));
        log_test(log, "(" + std::to_string(p) + ", " + std::to_string(q) + ")", t);
        const pm::PowerLaw law = pm::resolve_shell_law(c.material.bond.nearest, c.material.r0);
        groups.push_back(test_group("tests/pq_" + std::to_string(p) + "_" + std::to_string(q), t));
        rows.push_back({double(p), double(q), law.G, c.material.bond.critical_stretch,
                        c.ideal_strength, t.E_eff, t.E_bridge, t.E_eff / t.E_bridge,
                        t.E_eff / spec.target.E, t.nu_eff});
      } catch (const std::invalid_argument& e) {
        rec.notes.push_back("(p, q) = (" + std::to_string(p) + ", " + std::to_string(q) +
                            "): cannot meet the targets: " + e.what());
        log << "  (" << p << ", " << q << "): " << e.what() << "\n";
      }
    }
    write_csv(file("pq_sweep.csv"),
              {"p", "q", "G", "critical_stretch", "ideal_strength", "E_eff", "E_bridge", "E_ratio",
               "E_over_target", "nu_eff"},
              rows);
    rec.files.push_back("pq_sweep.csv");
    rec.series.push_back({"pq_sweep",
                          "E_eff / E_target against q (each (p, q) calibrated)",
                          "pq_sweep.csv",
                          "q",
                          {"E_over_target"},
                          "q",
                          "E_eff / E_target",
                          false,
                          false,
                          "sweeps"});
  }

  // 5. r0 sweep at the calibrated G (paper I: E ~ G / r0^(p+1) at fixed G).
  if (!spec.sweep.r0_list.empty()) {
    std::vector<std::vector<double>> rows;
    log << "r0 sweep at fixed G:\n";
    for (double r0 : spec.sweep.r0_list) {
      bridge::LatticeMaterial m = mat;
      m.r0 = r0;
      const pm::PowerLaw l1 = pm::resolve_shell_law(mat.bond.nearest, mat.r0);
      m.bond.nearest.k.reset();
      m.bond.nearest.G = l1.G;
      if (m.bond.next) {
        const pm::PowerLaw l2 =
            pm::resolve_shell_law(*mat.bond.next, pm::shell_distance(mat.lattice, mat.r0, 1));
        m.bond.next->k.reset();
        m.bond.next->G = l2.G;
      }
      const ElasticTestResult t = run_elastic_test(specimen(m, el));
      log_test(log, "r0 = " + fmt(r0, 4) + " m", t);
      groups.push_back(test_group("tests/r0_" + std::to_string(rows.size()), t));
      const pm::PowerLaw l = pm::resolve_shell_law(m.bond.nearest, r0);
      rows.push_back({r0, l.stiffness(r0), t.E_bridge, t.E_eff, t.E_eff / t.E_bridge,
                      t.E_eff / spec.target.E});
    }
    write_csv(file("r0_sweep.csv"), {"r0", "k", "E_bridge", "E_eff", "E_ratio", "E_over_target"},
              rows);
    rec.files.push_back("r0_sweep.csv");
    rec.series.push_back({"r0_sweep",
                          "E against r0 at the calibrated G",
                          "r0_sweep.csv",
                          "r0",
                          {"E_eff", "E_bridge"},
                          "r0 [m]",
                          "E [Pa]",
                          true,
                          true,
                          "sweeps"});
  }

  // 6. What the lattice cannot do.
  if (mat.lattice == pm::LatticeKind::Hex2D) {
    std::string match = "no nu given";
    if (spec.nu)
      match = std::abs(*spec.nu - 1.0 / 3) < 1e-3
                  ? "the target nu = " + fmt(*spec.nu, 4) + " matches the plane-stress reading"
              : std::abs(*spec.nu - 0.25) < 1e-3
                  ? "the target nu = " + fmt(*spec.nu, 4) +
                        " matches the plane-strain reading (pm's 2-D runs and this calibration use "
                        "plane stress)"
                  : "the target nu = " + fmt(*spec.nu, 4) +
                        " matches neither: a central-force hex lattice cannot produce it";
    rec.limits.push_back("hex2d: nu is 1/3 in plane stress and 1/4 in the plane-strain reading "
                         "(measured nu_eff = " +
                         fmt(base.nu_eff, 5) + "); " + match + ".");
  } else {
    rec.limits.push_back("bcc3d: cubic, not isotropic (Zener A = " +
                         fmt(bridge::forward_report(mat).cubic->zener, 4) +
                         "); E and nu are along [100] (nu100 = " + fmt(nu_bridge, 5) +
                         ", measured " + fmt(base.nu_eff, 5) + "). C12 = C44 (Cauchy relation).");
  }
  {
    const auto fe = bridge::fracture_energies(mat);
    double gamma = fe.front().energy;
    std::string plane = fe.front().label;
    for (const auto& f : fe)
      if (f.energy < gamma) {
        gamma = f.energy;
        plane = f.label;
      }
    H5Group g;
    g.path = "fracture";
    g.numbers = {{"Gamma_min", gamma}};
    for (const auto& f : fe)
      g.numbers.push_back({"Gamma " + f.label, f.energy});
    std::optional<double> Gc = spec.G_c;
    std::string from = "G_c";
    if (spec.K_IC) {
      // hex2d: plane stress G_c = K_IC^2 / E; bcc3d: plane strain K_IC^2 (1 - nu^2) / E.
      Gc = *spec.K_IC * *spec.K_IC / spec.target.E *
           (mat.lattice == pm::LatticeKind::Hex2D ? 1.0 : 1.0 - nu_bridge * nu_bridge);
      from = mat.lattice == pm::LatticeKind::Hex2D ? "K_IC^2 / E (plane stress)"
                                                   : "K_IC^2 (1 - nu^2) / E (plane strain)";
    }
    // With [strength] the final bond is the strength test's (its own limit line follows);
    // this one is the bridge's, calibrated on the Cauchy-Born strength.
    std::string line = std::string(spec.strength ? "fracture energy of the bridge's bond (before "
                                                   "the strength tests; critical stretch " +
                                                       fmt(mat.bond.critical_stretch, 4) + ")"
                                                 : "fracture energy of the calibrated bond") +
                       " (bonds cut to their break length, weakest plane '" + plane +
                       "'): Gamma = " + fmt(gamma, 5) + " J/m^2";
    if (Gc) {
      // Gamma scales as r0^m at fixed E and sigma_t; m measured by recalibrating at 2 r0.
      bridge::CalibrationTarget t2 = spec.target;
      t2.r0 *= 2;
      if (t2.thickness > 0 && mat.lattice == pm::LatticeKind::Hex2D)
        t2.thickness = spec.target.thickness; // the plate keeps its thickness
      const auto fe2 = bridge::fracture_energies(bridge::calibrate(t2).material);
      double gamma2 = fe2.front().energy;
      for (const auto& f : fe2)
        gamma2 = std::min(gamma2, f.energy);
      const double m_exp = std::log(gamma2 / gamma) / std::log(2.0);
      const double r0_match = spec.target.r0 * std::pow(*Gc / gamma, 1.0 / m_exp);
      line += " against the target " + fmt(*Gc, 5) + " J/m^2 (" + from + "): ratio " +
              fmt(gamma / *Gc, 4) + ". At fixed E and sigma_t Gamma ~ r0^" + fmt(m_exp, 4) +
              ", so r0 = " + fmt(r0_match, 4) +
              " m would match strength and fracture energy "
              "together (then the specimen needs that spacing).";
      g.numbers.push_back({"G_c_target", *Gc});
      g.numbers.push_back({"r0_exponent", m_exp});
      g.numbers.push_back({"r0_match", r0_match});
    } else {
      line += " (no G_c or K_IC target given).";
    }
    rec.limits.push_back(line);
    groups.push_back(g);
  }
  rec.limits.push_back("E_eff of a finite specimen is below the bridge's infinite-lattice E by "
                       "the free surfaces: " +
                       fmt(100 * (1 - base.E_eff / base.E_bridge), 3) +
                       " % at the elastic test's size.");

  // 7. [strength]: the break parameter calibrated on a virtual strength test; its bond
  // replaces the bridge's as the result (the bridge's stays in calibration.h5, "spec").
  if (spec.strength) {
    log << "strength: calibrating the critical stretch on a virtual test\n";
    const std::string bridge_bond = rec.result_toml;
    rec.result_toml.clear();
    calibrate_strength(mat, *spec.strength, options.out_dir, rec,
                       options.threads > 0 ? options.threads : 1);
    std::ofstream out(file("calibrated_bond.toml"));
    out << "# " << spec.name << ": calibrated by pmfrag calibrate from " << spec.path << "\n"
        << rec.result_toml;
    if (!out)
      throw pm::OutputError("cannot write " + file("calibrated_bond.toml"));
    rec.notes.push_back("The bond from the bridge alone (strength from the Cauchy-Born "
                        "estimate), before the strength tests:\n" +
                        bridge_bond);
  }

  write_calibration_h5(file("calibration.h5"), "spec", spec.path, spec.text, groups);
  rec.files.insert(rec.files.begin(), "calibration.h5");
  rec.files.push_back("calibrated_bond.toml");
  rec.notes.push_back(
      "method: Newton static equilibrium on the real bond laws (validation/static_equilibrium), "
      "grips prescribed along " +
      ax + ", strain " + fmt(el.strain, 3) + "; wall " +
      fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(), 3) +
      " s");
  write_summary(options.out_dir, rec);
  return rec;
}

ReportRecord run_case_calibration(const std::string& case_path, const CalibrateOptions& options,
                                  std::ostream& log) {
  prepare_dir(options.out_dir);
  const auto file = [&](const std::string& name) {
    return (std::filesystem::path(options.out_dir) / name).string();
  };
  const pm::CaseFile cf = pm::open_case_file(case_path);
  const pm::ModelSpec& ms = cf.model;
  ReportRecord rec;
  rec.kind = "calibration";
  rec.title = "Virtual elastic tests of the phases of " + cf.name;
  rec.input_file = case_path;
  rec.input_text = read_text(case_path);
  std::vector<H5Group> groups;
  ElasticSettings el;
  const int dim = pm::lattice_dim(ms.specimen.lattice);
  el.axis = dim == 3 ? 2 : 1;
  if (dim == 3)
    el.width_r0 = el.height_r0 = el.depth_r0 = 12;
  for (const pm::PhaseSpec& ph : ms.phases) {
    const pm::BondTypeSpec* own = nullptr;
    for (const pm::BondTypeSpec& b : ms.bond_types)
      if (b.phase_a == ph.name && b.phase_b == ph.name)
        own = &b;
    if (!own) {
      rec.notes.push_back("phase " + ph.name + ": no bond type of its own, not tested");
      continue;
    }
    bridge::LatticeMaterial m;
    m.lattice = ms.specimen.lattice;
    m.r0 = ms.specimen.r0;
    m.thickness = ms.specimen.thickness;
    m.density = ph.density;
    m.bond = *own;
    const ElasticTestResult t = run_elastic_test(specimen(m, el));
    log_test(log, "phase " + ph.name + " (bond " + own->name + ")", t);
    const FemComparison c = compare_with_fem(t, el.boundary_layer_r0 * m.r0);
    H5Group g = test_group("tests/" + ph.name, t);
    add_fields(g, t, c, file("displacements_" + ph.name + ".csv"));
    groups.push_back(std::move(g));
    rec.files.push_back("displacements_" + ph.name + ".csv");
    const std::string label = ph.name + ": ";
    rec.checks.push_back(relative_check(label + "E_eff " + fmt(el.width_r0, 4) + " r0 (" +
                                            std::string(axis_name(el.axis)) + ") vs bridge",
                                        t.E_eff, t.E_bridge, "Pa", 0.02,
                                        "a finite specimen: the free surfaces lower E_eff"));
    rec.checks.push_back(
        relative_check(label + "nu_eff vs bridge nu", t.nu_eff, t.nu_bridge, "-", 0.02));
    fem_checks(rec, label, t, c, el.boundary_layer_r0);
    rec.fields.push_back({"displacements_" + ph.name,
                          ph.name + ": |u_pm - u_fem|",
                          "displacements_" + ph.name + ".csv",
                          {"diff_norm"},
                          "m",
                          "elastic"});
  }
  if (groups.empty())
    throw pm::CaseError(case_path + ": no phase has a bond type of its own to test");
  write_calibration_h5(file("calibration.h5"), "case", case_path, rec.input_text, groups);
  rec.files.insert(rec.files.begin(), "calibration.h5");
  write_summary(options.out_dir, rec);
  return rec;
}

int run_calibrate_command(const std::vector<std::string>& args, std::ostream& out,
                          std::ostream& err) {
  (void)err;
  CalibrateOptions opt;
  std::string path;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> const std::string& { return pm::option_value(args, k); };
    if (a == "--out") {
      opt.out_dir = value();
    } else if (a == "--threads") {
      opt.threads = pm::option_thread_count(a, value());
    } else if (!a.empty() && a[0] == '-') {
      throw pm::UsageError("unknown option '" + a + "'");
    } else if (path.empty()) {
      path = a;
    } else {
      throw pm::UsageError("takes one SPEC_OR_CASE.toml, got a second: '" + a + "'");
    }
  }
  if (path.empty())
    throw pm::UsageError("needs a spec or case file");
  if (opt.threads > 0) {
    pm::set_thread_count(opt.threads);
    fem::set_thread_limit(unsigned(opt.threads));
  }
  const ReportRecord rec = is_calibration_spec(path)
                               ? run_spec_calibration(read_calibration_spec(path), opt, out)
                               : run_case_calibration(path, opt, out);
  int failed = 0;
  for (const Check& c : rec.checks) {
    out << (c.pass ? "  pass  " : "  FAIL  ") << c.quantity << ": " << fmt(c.value) << " vs "
        << fmt(c.reference) << " (error " << fmt(c.error, 3) << ", tolerance " << c.tolerance
        << ")\n";
    failed += !c.pass;
  }
  for (const std::string& l : rec.limits)
    out << "  limit: " << l << "\n";
  out << "wrote " << opt.out_dir << "/summary.json and";
  for (const std::string& f : rec.files)
    out << " " << f;
  out << "\n" << failed << " of " << rec.checks.size() << " checks outside tolerance\n";
  return failed > 0 ? pm::kExitChecksFailed : pm::kExitOk;
}

} // namespace validation
