#include "validation/static_validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

#include <Eigen/Dense>

#include "fem_reference/case_adapter.hpp"
#include "fem_reference/elastic_model.hpp"
#include "pm/errors.hpp"
#include "pm/lattice.hpp"
#include "pm/model_builder.hpp"
#include "pm/run/threads.hpp"
#include "pm/shapes.hpp"
#include "validation/elastic_test.hpp"
#include "validation/static_equilibrium.hpp"

namespace validation {
namespace {

// Row-major on purpose: libgmsh instantiates ColPivHouseholderQR<MatrixXd> too, and the
// executable's -march=native copy of that symbol would be interposed on gmsh's (a crash in
// gmsh's meshing of curved outlines) until the mesher hides it.
using QrMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

const char* const kAxis[3] = {"x", "y", "z"};

// Largest |f| over [0, T] sampled, and where.
std::pair<double, double> peak_of(const pm::TimeFunction& f, double T) {
  double best = 0, at = 0;
  const int n = 4000;
  for (int k = 0; k <= n; ++k) {
    const double t = T * k / n, v = f(t);
    if (std::abs(v) > std::abs(best))
      best = v, at = t;
  }
  return {best, at};
}

// The static direction of a time function: the value at T, or the peak when that is zero.
double static_value(const pm::TimeFunction& f, double T) {
  const double end = f(T);
  const auto [peak, at] = peak_of(f, T);
  (void)at;
  return std::abs(end) > 1e-9 * std::abs(peak) ? end : peak;
}

// Displacement direction of a prescribed velocity: its integral over [0, T], or the
// velocity at its largest |v| when the integral vanishes (a pulse that returns).
double displacement_direction(const pm::TimeFunction& v, double T) {
  const double u = pm::TimeFunction::integral_of(v, 0.0)(T);
  const auto [peak, at] = peak_of(v, T);
  (void)at;
  if (peak == 0)
    return 0;
  return std::abs(u) > 1e-9 * std::abs(peak) * T ? u : peak;
}

double dist_segment(const pm::Point2& p, const pm::Point2& a, const pm::Point2& b) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double L2 = ex * ex + ey * ey;
  double s = L2 > 0 ? ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / L2 : 0;
  s = std::clamp(s, 0.0, 1.0);
  return std::hypot(p[0] - a[0] - s * ex, p[1] - a[1] - s * ey);
}

double dist_ring(const pm::Point2& p, const pm::Ring2D& ring) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < ring.size(); ++k)
    d = std::min(d, dist_segment(p, ring[k], ring[(k + 1) % ring.size()]));
  return d;
}

double ring_area(const pm::Ring2D& r) {
  double A = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const auto& p = r[k];
    const auto& q = r[(k + 1) % r.size()];
    A += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * std::abs(A);
}

// Rigid modes of the sites (translations, rotations about the centroid) whose restriction
// to the prescribed dofs vanishes: what the loads leave free.
Eigen::MatrixXd free_rigid_modes(const std::vector<double>& X, int dim,
                                 const std::vector<std::uint8_t>& kind) {
  const std::size_t n = X.size() / std::size_t(dim);
  const long ndof = long(X.size());
  double c[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a)
      c[a] += X[std::size_t(dim) * i + std::size_t(a)] / double(n);
  const int m = dim == 2 ? 3 : 6;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(ndof, m);
  for (std::size_t i = 0; i < n; ++i) {
    double x[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a)
      x[a] = X[std::size_t(dim) * i + std::size_t(a)] - c[a];
    const long b = long(dim) * long(i);
    for (int a = 0; a < dim; ++a)
      M(b + a, a) = 1;
    if (dim == 2) {
      M(b, 2) = -x[1];
      M(b + 1, 2) = x[0];
    } else {
      M(b + 1, 3) = -x[2], M(b + 2, 3) = x[1]; // e_x cross x
      M(b, 4) = x[2], M(b + 2, 4) = -x[0];     // e_y cross x
      M(b, 5) = -x[1], M(b + 1, 5) = x[0];     // e_z cross x
    }
  }
  for (int k = 0; k < m; ++k)
    M.col(k).normalize();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  for (long d = 0; d < ndof; ++d)
    if (kind[std::size_t(d)] == 1)
      G += M.row(d).transpose() * M.row(d);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  const double top = std::max(1.0, es.eigenvalues().maxCoeff());
  std::vector<int> free;
  for (int k = 0; k < m; ++k)
    if (es.eigenvalues()[k] <= 1e-12 * top)
      free.push_back(k);
  Eigen::MatrixXd Z(ndof, long(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k)
    Z.col(long(k)) = M * es.eigenvectors().col(free[k]);
  return Z;
}

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& columns) {
  std::ofstream f(path);
  for (std::size_t c = 0; c < header.size(); ++c)
    f << (c ? "," : "") << header[c];
  f << "\n" << std::setprecision(17);
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      f << (c ? "," : "") << columns[c][r];
    f << "\n";
  }
  if (!f)
    throw pm::OutputError("validate static: cannot write " + path);
}

// Least-squares fit of c0 + c1 (a/r)^2 + c2 (a/r)^4 to (r, s), evaluated at r = a.
double edge_value(const std::vector<double>& r, const std::vector<double>& s, double a) {
  Eigen::MatrixXd A(long(r.size()), 3);
  Eigen::VectorXd b(long(r.size()));
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double q = (a / r[k]) * (a / r[k]);
    A(long(k), 0) = 1, A(long(k), 1) = q, A(long(k), 2) = q * q;
    b[long(k)] = s[k];
  }
  const Eigen::VectorXd c = QrMatrix(A).colPivHouseholderQr().solve(b);
  return c.sum();
}

} // namespace

double heywood_ktn(double x) {
  return 2 + std::pow(1 - x, 3);
}

double howland_ktn(double x) {
  const double y = 1 - x;
  return 2 + 0.284 * y - 0.600 * y * y + 1.32 * y * y * y;
}

StaticValidationResult run_static_validation(const pm::CaseFile& cf,
                                             const StaticValidationOptions& opt,
                                             std::ostream& log) {
  const auto t_start = Clock::now();
  StaticValidationResult res;
  const auto& spec = cf.model.specimen;
  const double r0 = spec.r0;
  const int dim = pm::lattice_dim(spec.lattice);
  res.dim = dim;
  const double T = cf.end_time;
  if (opt.threads > 0) {
    pm::set_thread_count(opt.threads);
    fem::set_thread_limit(static_cast<unsigned>(opt.threads));
  }
  if (!(opt.strain > 0 && opt.strain < 0.05))
    throw pm::UsageError("validate static: --strain must lie in (0, 0.05)");

  // ---- the static loads of the case
  struct Load {
    std::string group, subject;
    bool support = true;
    std::uint8_t mask = 0;
    std::array<double, 3> value{}; // displacement direction [m] or force [N]
  };
  std::vector<Load> loads;
  bool moving = false;
  for (const auto& c : cf.model.constraints) {
    Load l{c.group, "boundary." + c.name, true, c.mask, {}};
    for (int k = 0; k < dim; ++k)
      if ((c.mask >> k) & 1u) {
        l.value[std::size_t(k)] = displacement_direction(c.velocity[std::size_t(k)], T);
        moving = moving || l.value[std::size_t(k)] != 0;
      }
    loads.push_back(l);
  }
  bool forced = false;
  for (const auto& f : cf.model.force_loads) {
    Load l{f.group, "boundary." + f.name, false, f.mask, {}};
    for (int k = 0; k < dim; ++k)
      if ((f.mask >> k) & 1u) {
        l.value[std::size_t(k)] = static_value(f.force[std::size_t(k)], T);
        forced = forced || l.value[std::size_t(k)] != 0;
      }
    loads.push_back(l);
  }
  if (!moving && !forced) {
    std::string what = cf.model.initial_velocities.empty()
                           ? "its [[boundary]] entries neither move a group nor load one"
                           : "it has only [[initial_velocity]] (a dynamic load) and its "
                             "[[boundary]] entries neither move a group nor load one";
    throw pm::CaseError(cf.path + ": validate static: the case has no static load: " + what +
                        ". Add a [[boundary]] with type = \"velocity\" (its velocity gives the "
                        "displacement direction; it is scaled to --strain) or type = \"force\" "
                        "on a group, and hold another group with type = \"fixed\" (e.g. pull "
                        "one end of the specimen and fix the other).");
  }
  bool supported = false;
  for (const Load& l : loads)
    supported = supported || (l.support && l.mask != 0);
  if (!supported)
    throw pm::CaseError(cf.path +
                        ": validate static: no [[boundary]] holds the specimen (only "
                        "forces): add a type = \"fixed\" or \"velocity\" boundary on a group, "
                        "so that the static problem has a support");
  if (!cf.model.contact_only_pairs.empty())
    throw pm::CaseError(cf.location_of("specimen") +
                        ": validate static: the case has contact-only phase pairs (a platen); "
                        "a static comparison needs one bonded specimen without contacts");

  // ---- the engine's specimen
  pm::BuiltModel built = pm::build_model(cf.model);
  const pm::Model& model = built.model;
  const pm::State& state = built.state;
  const pm::Particles& P = state.particles;
  const std::size_t n = P.size();
  res.particles = n;
  for (std::size_t i = 0; i < n; ++i)
    res.bonds += std::size_t(state.slots.intact_count(i));
  res.bonds /= 2;
  res.X.resize(std::size_t(dim) * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c)
      res.X[std::size_t(dim) * i + std::size_t(c)] = P.x[std::size_t(c)][i];
  auto group_of = [&](const std::string& name) -> const pm::Group& {
    for (const pm::Group& g : model.groups)
      if (g.name == name)
        return g;
    throw pm::ModelError("validate static: no group '" + name + "'", "group." + name);
  };

  // ---- the FEM of the same case with the unscaled static loads
  auto t0 = Clock::now();
  fem::CaseOptions copt;
  copt.mesh_size = opt.fem_mesh_size > 0 ? opt.fem_mesh_size : 2 * r0;
  fem::CaseProblem cp = fem::case_problem(cf, copt);
  fem::Problem& prob = cp.problem;
  res.material_notes = cp.material_notes;
  for (fem::Material& m : prob.materials) {
    m.E *= opt.fem_modulus_factor;
    m.C11 *= opt.fem_modulus_factor;
    m.C12 *= opt.fem_modulus_factor;
    m.C44 *= opt.fem_modulus_factor;
  }
  prob.initial_velocities.clear();
  {
    std::size_t ci = 0, fi = 0;
    for (const Load& l : loads) {
      const fem::Vector v{l.value[0], l.value[1], l.value[2]};
      if (l.support) {
        prob.dirichlet.at(ci++).displacement = [v](const fem::Point&, double) { return v; };
      } else {
        prob.loads.at(fi++).force = [v](double) { return v; };
      }
    }
  }
  fem::Discretisation disc;
  disc.degree = opt.fem_degree;
  auto fm = fem::make_model(prob, disc);
  res.fem_cells = fm->mesh_stats().cells;
  res.fem_dofs = fm->mesh_stats().dofs;
  log << "validate static: FEM Q" << disc.degree << ", " << res.fem_cells << " cells, "
      << res.fem_dofs << " DoFs, h = " << fmt(copt.mesh_size) << " m\n";
  fem::StaticOptions fso;
  fso.relative_tolerance = 1e-12;
  const fem::SolveStats fst = fm->solve_static(fso);
  res.fem_solver = fst.solver;
  // FEM displacement at the sites (unscaled); a site on the outline that the point search
  // misses is retried nudged towards the specimen's centre.
  const pm::Bounds bb = spec.shape->bounds();
  double centre[3] = {0, 0, 0};
  for (int c = 0; c < dim; ++c)
    centre[c] = 0.5 * (bb.lo[c] + bb.hi[c]);
  std::vector<fem::Point> site(n);
  res.u_fem.assign(std::size_t(dim) * n, 0.0);
  std::size_t missed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    fem::Point x{0, 0, 0};
    for (int c = 0; c < dim; ++c)
      x[std::size_t(c)] = res.X[std::size_t(dim) * i + std::size_t(c)];
    fem::Vector u{};
    bool found = false;
    for (double nudge : {0.0, 1e-9, 1e-6, 1e-3}) {
      fem::Point y = x;
      for (int c = 0; c < dim; ++c)
        y[std::size_t(c)] += nudge * r0 * (centre[c] - x[std::size_t(c)]) /
                             std::max(r0, std::abs(centre[c] - x[std::size_t(c)]));
      try {
        u = fm->displacement(y);
        x = y;
        found = true;
        break;
      } catch (const pm::ModelError&) {
      }
    }
    if (!found)
      ++missed;
    site[i] = x;
    for (int c = 0; c < dim; ++c)
      res.u_fem[std::size_t(dim) * i + std::size_t(c)] = found ? u[std::size_t(c)] : NAN;
  }
  if (missed)
    throw pm::ModelError("validate static: " + std::to_string(missed) +
                         " particle sites lie outside the FEM mesh (outline and lattice "
                         "disagree by more than 1e-3 r0)");

  // ---- nominal strain of the unscaled loads and the scale factor
  struct Anchor {
    const pm::Group* g;
    std::array<double, 3> X{}, u{};
  };
  std::vector<Anchor> anchors;
  for (const Load& l : loads) {
    const pm::Group& g = group_of(l.group);
    if (std::any_of(anchors.begin(), anchors.end(), [&](const Anchor& a) { return a.g == &g; }))
      continue;
    Anchor a{&g, {}, {}};
    for (std::uint32_t i : g.particles)
      for (int c = 0; c < dim; ++c) {
        a.X[std::size_t(c)] += res.X[std::size_t(dim) * i + std::size_t(c)];
        a.u[std::size_t(c)] += res.u_fem[std::size_t(dim) * i + std::size_t(c)];
      }
    for (int c = 0; c < dim; ++c)
      a.X[std::size_t(c)] /= double(g.particles.size()),
          a.u[std::size_t(c)] /= double(g.particles.size());
    anchors.push_back(a);
  }
  auto dist = [dim](const std::array<double, 3>& p, const std::array<double, 3>& q) {
    double s = 0;
    for (int c = 0; c < dim; ++c)
      s += (p[std::size_t(c)] - q[std::size_t(c)]) * (p[std::size_t(c)] - q[std::size_t(c)]);
    return std::sqrt(s);
  };
  double eps1 = 0;
  for (std::size_t a = 0; a < anchors.size(); ++a)
    for (std::size_t b = a + 1; b < anchors.size(); ++b) {
      const double L = dist(anchors[a].X, anchors[b].X);
      if (L > r0)
        eps1 = std::max(eps1, dist(anchors[a].u, anchors[b].u) / L);
    }
  if (eps1 == 0 && !anchors.empty()) { // one group: its own spread against the sites'
    const Anchor& a = anchors[0];
    double umax = 0, xmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::array<double, 3> x{}, u{};
      for (int c = 0; c < dim; ++c)
        x[std::size_t(c)] = res.X[std::size_t(dim) * i + std::size_t(c)],
        u[std::size_t(c)] = res.u_fem[std::size_t(dim) * i + std::size_t(c)];
      umax = std::max(umax, dist(u, a.u));
      xmax = std::max(xmax, dist(x, a.X));
    }
    eps1 = xmax > 0 ? umax / xmax : 0;
  }
  if (!(eps1 > 0) || !std::isfinite(eps1))
    throw pm::CaseError(cf.path +
                        ": validate static: the loads do not strain the specimen (they "
                        "move it rigidly); prescribe different motions on two groups, e.g. fix "
                        "one end and pull the other");
  res.scale = opt.strain / eps1;
  res.strain = opt.strain;
  for (double& u : res.u_fem)
    u *= res.scale;
  std::vector<fem::Reaction> fem_reactions = fm->reactions();
  for (fem::Reaction& r : fem_reactions)
    for (double& f : r.force)
      f *= res.scale;
  res.fem_wall_s = seconds_since(t0);

  // ---- PM statics with the scaled loads
  t0 = Clock::now();
  std::vector<PrescribedDisplacement> pres;
  StaticOptions sopt;
  sopt.initial_u = res.u_fem; // the linear FEM solution: Newton starts close
  for (const Load& l : loads) {
    if (l.support) {
      const pm::Vec3 u{res.scale * l.value[0], res.scale * l.value[1], res.scale * l.value[2]};
      pres.push_back({l.group, l.mask, [u](const pm::Vec3&) { return u; }});
    } else {
      if (sopt.external_force.empty())
        sopt.external_force.assign(std::size_t(dim) * n, 0.0);
      const pm::Group& g = group_of(l.group);
      for (std::uint32_t i : g.particles)
        for (int c = 0; c < dim; ++c)
          if ((l.mask >> c) & 1u)
            sopt.external_force[std::size_t(dim) * i + std::size_t(c)] +=
                res.scale * l.value[std::size_t(c)] / double(g.particles.size());
    }
  }
  log << "validate static: PM " << n << " particles, " << res.bonds << " bonds, strain "
      << fmt(opt.strain) << " (load scale " << fmt(res.scale) << ")\n";
  const StaticResult sr = solve_static(model, state, pres, sopt);
  log << "validate static: Newton |R| [N]:";
  for (double x : sr.residual_history)
    log << " " << fmt(x, 3);
  log << " (reactions " << fmt(sr.reaction_norm, 3) << " N), " << fmt(seconds_since(t0), 3)
      << " s\n";
  res.newton_iterations = sr.iterations;
  res.pm_solver = sr.solver;
  res.u_pm = sr.u;
  res.pm_wall_s = seconds_since(t0);

  // Remove the rigid motion the loads leave free (pinned differently by the two solvers).
  {
    const Eigen::MatrixXd Z = free_rigid_modes(res.X, dim, sr.prescribed);
    res.free_rigid_modes = int(Z.cols());
    if (Z.cols() > 0) {
      Eigen::VectorXd d(long(res.X.size()));
      for (std::size_t k = 0; k < res.X.size(); ++k)
        d[long(k)] = res.u_pm[k] - res.u_fem[k];
      const Eigen::VectorXd coef = QrMatrix(Z).colPivHouseholderQr().solve(d);
      const Eigen::VectorXd rigid = Z * coef;
      for (std::size_t k = 0; k < res.X.size(); ++k)
        res.u_pm[k] -= rigid[long(k)];
    }
  }

  // ---- distance of every site to the boundary
  pm::RegionPtr body = spec.shape;
  for (const auto& v : spec.voids)
    body = pm::make_difference(body, v);
  res.boundary_layer = opt.boundary_layer_r0 * r0;
  res.wall.assign(n, 0.0);
  std::vector<std::uint8_t> interior(n, 0);
  std::optional<pm::Outline2D> outline;
  if (dim == 2)
    outline = pm::outline(*body);
  for (std::size_t i = 0; i < n; ++i) {
    const pm::Vec3 x = P.position(i);
    double w = std::numeric_limits<double>::infinity();
    if (outline) {
      const pm::Point2 p{x[0], x[1]};
      for (const auto& poly : *outline) {
        w = std::min(w, dist_ring(p, poly.outer));
        for (const auto& h : poly.holes)
          w = std::min(w, dist_ring(p, h));
      }
      interior[i] = w > res.boundary_layer;
    } else { // bounding box of the shape, and the voids by their tolerance test
      for (int c = 0; c < dim; ++c)
        w = std::min({w, x[std::size_t(c)] - bb.lo[c], bb.hi[c] - x[std::size_t(c)]});
      bool near_void = false;
      for (const auto& v : spec.voids)
        near_void = near_void || v->contains(x, res.boundary_layer);
      interior[i] = w > res.boundary_layer && !near_void;
    }
    res.wall[i] = w;
  }

  auto measure = [&](bool interior_only) {
    SiteError e;
    double dd = 0, uu = 0, dmax = 0, umax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (interior_only && !interior[i])
        continue;
      double di = 0, ui = 0;
      for (int c = 0; c < dim; ++c) {
        const std::size_t k = std::size_t(dim) * i + std::size_t(c);
        di += (res.u_pm[k] - res.u_fem[k]) * (res.u_pm[k] - res.u_fem[k]);
        ui += res.u_fem[k] * res.u_fem[k];
      }
      dd += di, uu += ui;
      dmax = std::max(dmax, std::sqrt(di));
      umax = std::max(umax, std::sqrt(ui));
      ++e.points;
    }
    e.l2 = uu > 0 ? std::sqrt(dd / uu) : 0;
    e.max = umax > 0 ? dmax / umax : 0;
    return e;
  };
  res.all = measure(false);
  res.interior = measure(true);

  // ---- reactions of every loaded group
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const Load& l = loads[k];
    GroupReaction gr;
    gr.group = l.group;
    gr.support = l.support;
    for (int c = 0; c < dim; ++c)
      gr.components[std::size_t(c)] = (l.mask >> c) & 1u;
    if (l.support) {
      for (int c = 0; c < dim; ++c)
        gr.pm[std::size_t(c)] = sr.group_reaction(model, l.group, c);
      for (const fem::Reaction& r : fem_reactions)
        if (r.group == l.group)
          for (int c = 0; c < dim; ++c)
            gr.fem[std::size_t(c)] = r.force[std::size_t(c)];
    } else {
      for (int c = 0; c < dim; ++c)
        gr.pm[std::size_t(c)] = gr.fem[std::size_t(c)] = res.scale * l.value[std::size_t(c)];
    }
    res.reactions.push_back(gr);
  }

  // ---- site stresses: the PM virial and the FEM at the same points
  const double V = pm::site_measure(spec.lattice, r0) * (dim == 2 ? spec.thickness : 1.0);
  res.s_pm.assign(n, {});
  res.s_fem.assign(n, {});
  {
    const int vi[3][3] = {{0, 5, 4}, {5, 1, 3}, {4, 3, 2}};
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < state.slots.stride; ++k) {
        const std::size_t s = state.slots.slot(i, k);
        const std::size_t j = state.slots.neighbour[s];
        const int bc = state.slots.bond_class[s];
        if (bc == 0 || j == i)
          continue;
        double dx[3] = {0, 0, 0}, r2 = 0;
        for (int c = 0; c < dim; ++c) {
          const std::size_t a = std::size_t(dim) * j + std::size_t(c),
                            b = std::size_t(dim) * i + std::size_t(c);
          dx[c] = (res.X[a] - res.X[b]) + (sr.u[a] - sr.u[b]);
          r2 += dx[c] * dx[c];
        }
        const double r = std::sqrt(r2);
        // The bond's own law w s F_c(r / s) (pm/bond_slots.hpp); tension [N].
        const double sc = state.slots.scale(s);
        const double Tn =
            -state.slots.weight(s) * sc * model.classes.classes[std::size_t(bc)].law.force(r / sc);
        // Half of each bond to each end: this particle's slots hold every bond once.
        for (int a = 0; a < dim; ++a)
          for (int b = a; b < dim; ++b)
            res.s_pm[i][std::size_t(vi[a][b])] += 0.5 * Tn * dx[a] * dx[b] / r / V;
      }
    for (std::size_t i = 0; i < n; ++i) {
      fem::Voigt s = fm->stress(site[i]);
      for (double& v : s)
        v *= res.scale;
      res.s_fem[i] = s;
    }
  }

  // ---- stress concentration: a plate with one round central hole under uniaxial load
  if (!spec.voids.empty()) {
    HoleConcentration hc;
    // Load axis: the component of the largest support reaction.
    std::array<double, 3> Rsum{};
    for (const GroupReaction& gr : res.reactions)
      for (int c = 0; c < dim; ++c)
        Rsum[std::size_t(c)] += std::abs(gr.fem[std::size_t(c)]);
    hc.axis = int(std::max_element(Rsum.begin(), Rsum.begin() + dim) - Rsum.begin());
    const int a = hc.axis, b = 1 - a;
    const auto shape_outline = dim == 2 ? pm::outline(*spec.shape) : std::nullopt;
    const auto void_outline = dim == 2 && spec.voids.size() == 1 ? pm::outline(*spec.voids[0])
                                                                 : std::optional<pm::Outline2D>{};
    if (dim != 2)
      hc.reason = "3-D: no finite-width formula is applied";
    else if (spec.voids.size() != 1)
      hc.reason = std::to_string(spec.voids.size()) + " voids (the formula is for one hole)";
    else if (!shape_outline || shape_outline->size() != 1 || !(*shape_outline)[0].holes.empty() ||
             std::abs(ring_area((*shape_outline)[0].outer) -
                      (bb.hi[0] - bb.lo[0]) * (bb.hi[1] - bb.lo[1])) >
                 1e-9 * (bb.hi[0] - bb.lo[0]) * (bb.hi[1] - bb.lo[1]))
      hc.reason = "the specimen is not a rectangle";
    else if (!spec.inclusions.empty())
      hc.reason = "the specimen has inclusions (the formula is for one material)";
    else if (Rsum[std::size_t(b)] > 0.02 * Rsum[std::size_t(a)])
      hc.reason = "the load is not uniaxial (reactions across the load axis are " +
                  fmt(100 * Rsum[std::size_t(b)] / Rsum[std::size_t(a)], 3) + " % of the axial)";
    if (hc.reason.empty()) {
      const pm::Bounds vb = spec.voids[0]->bounds();
      const double ex = vb.hi[0] - vb.lo[0], ey = vb.hi[1] - vb.lo[1];
      hc.d = vb.hi[b] - vb.lo[b];
      hc.a = 0.5 * hc.d;
      hc.W = bb.hi[b] - bb.lo[b];
      hc.t = spec.thickness;
      const double cb = 0.5 * (vb.lo[b] + vb.hi[b]), ca = 0.5 * (vb.lo[a] + vb.hi[a]);
      const double area =
          void_outline && void_outline->size() == 1 ? ring_area((*void_outline)[0].outer) : 0.0;
      if (std::abs(ex - ey) > 0.02 * std::max(ex, ey) ||
          std::abs(area - std::numbers::pi * hc.a * hc.a) > 0.02 * std::numbers::pi * hc.a * hc.a)
        hc.reason = "the hole is not round (extents " + fmt(ex) + " x " + fmt(ey) + " m, area " +
                    fmt(area) + " m^2)";
      else if (std::abs(cb - 0.5 * (bb.lo[b] + bb.hi[b])) > 0.01 * hc.W)
        hc.reason = "the hole is off the plate's centre line";
      else if (vb.lo[b] <= bb.lo[b] || vb.hi[b] >= bb.hi[b] || vb.lo[a] <= bb.lo[a] ||
               vb.hi[a] >= bb.hi[a])
        hc.reason = "the hole touches the plate's edge";
      if (hc.reason.empty()) {
        hc.heywood = true;
        for (const GroupReaction& gr : res.reactions) {
          hc.F_pm += 0.5 * std::abs(gr.pm[std::size_t(a)]);
          hc.F_fem += 0.5 * std::abs(gr.fem[std::size_t(a)]);
        }
        hc.sigma_net_fem = hc.F_fem / ((hc.W - hc.d) * hc.t);
        const int va = a == 0 ? 0 : 1; // Voigt index of the stress along the load
        const double band = 0.5 * layer_spacing(spec.lattice, r0, a) * 1.001;
        // The fit runs from the boundary layer (inside it the lattice's surface rows are softer
        // than the continuum) to a + max(a/2, layer + 10 r0).
        const double fit_lo = hc.a + res.boundary_layer;
        const double fit_hi = hc.a + std::max(0.5 * hc.a, res.boundary_layer + 10 * r0);
        std::vector<double> r, spm, sfem;
        for (std::size_t i = 0; i < n; ++i) {
          const double xa = res.X[2 * i + std::size_t(a)], xb = res.X[2 * i + std::size_t(b)];
          const double rr = std::abs(xb - cb);
          if (std::abs(xa - ca) <= band && rr > hc.a && rr <= fit_hi) {
            r.push_back(rr);
            spm.push_back(res.s_pm[i][std::size_t(va)]);
            sfem.push_back(res.s_fem[i][std::size_t(va)]);
          }
        }
        // The lattice's hole edge: midway between the first kept site on the ligament and
        // the removed one before it (one site spacing along the line inwards).
        std::vector<double> sorted = r;
        std::sort(sorted.begin(), sorted.end());
        double step = std::numeric_limits<double>::infinity();
        for (std::size_t k = 1; k < sorted.size(); ++k)
          if (sorted[k] - sorted[k - 1] > 1e-6 * r0)
            step = std::min(step, sorted[k] - sorted[k - 1]);
        if (sorted.size() >= 2 && std::isfinite(step)) {
          hc.r_first = sorted.front();
          hc.a_pm = hc.r_first - 0.5 * step;
        }
        std::vector<double> rf, pf, ff;
        for (std::size_t k = 0; k < r.size(); ++k)
          if (r[k] >= fit_lo - 1e-9 * r0)
            rf.push_back(r[k]), pf.push_back(spm[k]), ff.push_back(sfem[k]);
        hc.fit_lo = fit_lo, hc.fit_hi = fit_hi;
        if (!r.empty()) { // the site nearest the edge on the ligament: the raw peak
          const std::size_t k0 = std::size_t(std::min_element(r.begin(), r.end()) - r.begin());
          hc.edge_site_pm = spm[k0], hc.edge_site_fem = sfem[k0];
        }
        hc.ligament_sites = rf.size();
        if (rf.size() < 6) {
          hc.heywood = false;
          hc.reason = "only " + std::to_string(rf.size()) +
                      " sites on the ligament between the boundary layer and the fit's end (the "
                      "hole is too small for the layer)";
        } else {
          hc.sigma_net_pm = hc.F_pm / ((hc.W - 2 * hc.a_pm) * hc.t);
          hc.kt_pm = edge_value(rf, pf, hc.a_pm) / hc.sigma_net_pm;
          hc.kt_fem = edge_value(rf, ff, hc.a) / hc.sigma_net_fem;
          hc.kt_heywood = heywood_ktn(hc.d / hc.W);
          hc.kt_howland = howland_ktn(hc.d / hc.W);
          hc.kt_heywood_pm = heywood_ktn(2 * hc.a_pm / hc.W);
          hc.kt_howland_pm = howland_ktn(2 * hc.a_pm / hc.W);
          hc.r = r, hc.s_pm = spm, hc.s_fem = sfem;
        }
      }
    }
    res.hole = hc;
  }
  res.total_wall_s = seconds_since(t_start);

  // ---- the record
  ReportRecord& rec = res.record;
  rec.kind = "static_validation";
  rec.title = "Static validation: " + cf.name + " (PM vs FEM at strain " + fmt(opt.strain, 3) + ")";
  rec.input_file = cf.path;
  rec.input_text = cf.resolved_toml;
  const std::string bl = fmt(opt.boundary_layer_r0, 3) + " r0";
  auto site_check = [&](const std::string& q, double v, double tol, const std::string& note) {
    rec.checks.push_back(Check{q, v, 0, "-", v, tol, v <= tol, note});
  };
  site_check("L2(u_PM - u_FEM)/|u_FEM| beyond " + bl + " of the boundary", res.interior.l2,
             opt.l2_tolerance,
             std::to_string(res.interior.points) +
                 " sites; sqrt(sum |d|^2 / sum |u_FEM|^2) at the particle sites");
  site_check("max |u_PM - u_FEM| / max |u_FEM| beyond " + bl + " of the boundary", res.interior.max,
             opt.max_tolerance, std::to_string(res.interior.points) + " sites");
  double Rmax = 0;
  for (const GroupReaction& gr : res.reactions)
    for (int c = 0; c < dim; ++c)
      Rmax = std::max(Rmax, std::abs(gr.fem[std::size_t(c)]));
  for (const GroupReaction& gr : res.reactions) {
    if (!gr.support)
      continue;
    for (int c = 0; c < dim; ++c)
      if (gr.components[std::size_t(c)] && std::abs(gr.fem[std::size_t(c)]) > 1e-3 * Rmax)
        rec.checks.push_back(relative_check("reaction " + gr.group + " F" + kAxis[c] + " PM vs FEM",
                                            gr.pm[std::size_t(c)], gr.fem[std::size_t(c)], "N",
                                            opt.reaction_tolerance,
                                            "sum of the support forces on the group"));
  }
  const std::string hey_note =
      "finite-width reference: Howland's series solution for a central hole in a strip under "
      "remote tension, as Peterson's fit K_tn = 2 + 0.284 (1 - d/W) - 0.600 (1 - d/W)^2 + "
      "1.32 (1 - d/W)^3 (net section; Pilkey & Pilkey, Peterson's Stress Concentration "
      "Factors, chart 4.1; 3.004 at d/W -> 0, Kirsch's 3.0); Heywood's 2 + (1 - d/W)^3 "
      "(Roark's) lies within 1.5 % of it for d/W <= 0.5. K_tn from the ligament stresses "
      "beyond the boundary layer, extrapolated to the hole edge (fit of c0 + c1 (a/r)^2 + "
      "c2 (a/r)^4)";
  if (res.hole && res.hole->heywood) {
    const HoleConcentration& hc = *res.hole;
    rec.checks.push_back(
        relative_check("K_tn PM vs Howland (lattice d/W = " + fmt(2 * hc.a_pm / hc.W, 4) + ")",
                       hc.kt_pm, hc.kt_howland_pm, "-", opt.kt_tolerance,
                       hey_note + "; the lattice's hole edge a_PM = " + fmt(hc.a_pm / r0, 4) +
                           " r0 (midway between the "
                           "first kept and the removed site on the ligament)"));
    rec.checks.push_back(relative_check("K_tn FEM vs Howland (d/W = " + fmt(hc.d / hc.W, 3) + ")",
                                        hc.kt_fem, hc.kt_howland, "-", opt.kt_tolerance, hey_note));
    rec.checks.push_back(relative_check("K_tn PM vs FEM", hc.kt_pm, hc.kt_fem, "-",
                                        opt.kt_tolerance, "the same fit on the same sites"));
    rec.notes.push_back(
        "Stress concentration (load along " + std::string(kAxis[hc.axis]) +
        "): W = " + fmt(hc.W / r0) + " r0, d = " + fmt(hc.d / r0) + " r0 (a = " + fmt(hc.a / r0) +
        " r0), d/W = " + fmt(hc.d / hc.W, 4) + "; sigma_net = F / ((W - d) t) = " +
        fmt(hc.sigma_net_pm) + " Pa (PM, with the lattice's edge a_PM = " + fmt(hc.a_pm / r0, 4) +
        " r0), " + fmt(hc.sigma_net_fem) + " Pa (FEM); K_tn PM " + fmt(hc.kt_pm, 5) + ", FEM " +
        fmt(hc.kt_fem, 5) + ", Heywood " + fmt(hc.kt_heywood, 5) + ", Howland (Peterson's fit) " +
        fmt(hc.kt_howland, 5) +
        "; Kirsch's 3.0 is the gross-section factor of an infinite plate (K_tg = K_tn W/(W-d): "
        "PM " +
        fmt(hc.kt_pm * hc.W / (hc.W - hc.d), 5) + "). " + std::to_string(hc.ligament_sites) +
        " ligament sites in the fit, r = " + fmt(hc.fit_lo / r0) + " .. " + fmt(hc.fit_hi / r0) +
        " r0. The site nearest the edge (r = " + fmt(hc.r_first / r0) +
        " r0, its virial lacks the removed bond): PM " + fmt(hc.edge_site_pm / hc.sigma_net_pm, 4) +
        ", FEM there " + fmt(hc.edge_site_fem / hc.sigma_net_fem, 4) + " sigma_net.");
  } else if (res.hole) {
    rec.notes.push_back("No Kirsch / finite-width comparison: " + res.hole->reason + ".");
  }
  rec.notes.push_back(
      "Loads: " + std::to_string(loads.size()) +
      " boundaries, static directions from the case (velocity: its integral over [0, "
      "end_time]; force: its value at end_time), all scaled by " +
      fmt(res.scale) + " to the nominal strain " + fmt(opt.strain, 3) +
      " (largest |u_a - u_b| / |X_a - X_b| over pairs of loaded groups).");
  rec.notes.push_back("Whole specimen (boundary layer included): L2 " + fmt(res.all.l2, 4) +
                      ", max " + fmt(res.all.max, 4) + " over " + std::to_string(res.all.points) +
                      " sites. Free rigid modes removed by least squares: " +
                      std::to_string(res.free_rigid_modes) + ".");
  rec.notes.push_back("PM: " + std::to_string(n) + " particles, " + std::to_string(res.bonds) +
                      " bonds, Newton " + std::to_string(res.newton_iterations) + " steps (" +
                      res.pm_solver + "), " + fmt(res.pm_wall_s, 3) + " s. FEM: Q" +
                      std::to_string(opt.fem_degree) + ", h = " + fmt(copt.mesh_size / r0, 3) +
                      " r0, " + std::to_string(res.fem_cells) + " cells, " +
                      std::to_string(res.fem_dofs) + " DoFs (" + res.fem_solver + "), " +
                      fmt(res.fem_wall_s, 3) + " s (mesh and set-up included). Total " +
                      fmt(res.total_wall_s, 3) + " s.");
  for (const std::string& m : res.material_notes)
    rec.notes.push_back("FEM material " + m);
  if (opt.fem_modulus_factor != 1)
    rec.notes.push_back("DELIBERATE MISMATCH: every FEM modulus is multiplied by " +
                        fmt(opt.fem_modulus_factor) + " (--fem-modulus-factor).");
  rec.limits.push_back(
      "The PM is compared with linear elasticity at small strain: the FEM uses the Cauchy-Born "
      "constants (a hex2d lattice is isotropic with nu = 1/3, read as plane stress), so "
      "surface relaxation, the lattice's discreteness near edges and holes (a layer of a few "
      "r0) and the bond law's anharmonicity are the expected differences.");
  if (dim == 3)
    rec.limits.push_back("3-D: the FEM mesh is a box mesh of the bounding box with the cells "
                         "outside the shape removed (a staircase on curved surfaces); the "
                         "boundary layer is measured from the bounding box and the voids.");

  // ---- files
  if (!opt.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(opt.out_dir, ec);
    if (ec)
      throw pm::OutputError("validate static: cannot create '" + opt.out_dir +
                            "': " + ec.message());
    auto path = [&](const std::string& f) {
      return (std::filesystem::path(opt.out_dir) / f).string();
    };
    std::vector<std::string> head;
    std::vector<std::vector<double>> cols;
    auto col = [&](const std::string& name) -> std::vector<double>& {
      head.push_back(name);
      cols.emplace_back();
      cols.back().reserve(n);
      return cols.back();
    };
    for (int c = 0; c < dim; ++c) {
      auto& v = col(kAxis[c]);
      for (std::size_t i = 0; i < n; ++i)
        v.push_back(res.X[std::size_t(dim) * i + std::size_t(c)]);
    }
    {
      auto& v = col("wall_distance");
      v = res.wall;
      auto& w = col("interior");
      for (std::size_t i = 0; i < n; ++i)
        w.push_back(interior[i]);
    }
    for (const char* who : {"pm", "fem"})
      for (int c = 0; c < dim; ++c) {
        auto& v = col(std::string(who) + "_u" + kAxis[c]);
        const auto& u = std::string(who) == "pm" ? res.u_pm : res.u_fem;
        for (std::size_t i = 0; i < n; ++i)
          v.push_back(u[std::size_t(dim) * i + std::size_t(c)]);
      }
    double umax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0;
      for (int c = 0; c < dim; ++c)
        s += res.u_fem[std::size_t(dim) * i + std::size_t(c)] *
             res.u_fem[std::size_t(dim) * i + std::size_t(c)];
      umax = std::max(umax, std::sqrt(s));
    }
    for (int c = 0; c < dim; ++c) {
      auto& v = col(std::string("diff_u") + kAxis[c] + "_rel");
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = std::size_t(dim) * i + std::size_t(c);
        v.push_back((res.u_pm[k] - res.u_fem[k]) / umax);
      }
    }
    {
      auto& v = col("diff_rel");
      for (std::size_t i = 0; i < n; ++i) {
        double s = 0;
        for (int c = 0; c < dim; ++c) {
          const std::size_t k = std::size_t(dim) * i + std::size_t(c);
          s += (res.u_pm[k] - res.u_fem[k]) * (res.u_pm[k] - res.u_fem[k]);
        }
        v.push_back(std::sqrt(s) / umax);
      }
    }
    const int va = res.hole ? (res.hole->axis == 0 ? 0 : 1) : (dim == 2 ? 1 : 2);
    const std::string sname = std::string("sigma_") + kAxis[va] + kAxis[va];
    for (const char* who : {"pm", "fem"}) {
      auto& v = col(std::string(who) + "_" + sname);
      const auto& s = std::string(who) == "pm" ? res.s_pm : res.s_fem;
      for (std::size_t i = 0; i < n; ++i)
        v.push_back(s[i][std::size_t(va)]);
    }
    write_csv(path("static_sites.csv"), head, cols);
    rec.fields.push_back(Field{
        "static_difference",
        "PM - FEM displacement at the sites, over max |u_FEM| (boundary "
        "layer " +
            bl + ")",
        "static_sites.csv",
        dim == 2
            ? std::vector<std::string>{"diff_rel", "diff_ux_rel", "diff_uy_rel"}
            : std::vector<std::string>{"diff_rel", "diff_ux_rel", "diff_uy_rel", "diff_uz_rel"},
        "-", "static"});
    rec.fields.push_back(Field{"static_displacement",
                               "Displacement along the load: PM and FEM",
                               "static_sites.csv",
                               {std::string("pm_u") + kAxis[va], std::string("fem_u") + kAxis[va]},
                               "m",
                               "static"});
    rec.fields.push_back(Field{"static_stress",
                               "Stress " + sname + ": PM (virial per site) and FEM at the sites",
                               "static_sites.csv",
                               {"pm_" + sname, "fem_" + sname},
                               "Pa",
                               "static"});

    // Reactions: one row per group and component.
    {
      std::ofstream f(path("static_reactions.csv"));
      f << "group,kind,component,pm_N,fem_N,relative_difference\n" << std::setprecision(10);
      for (const GroupReaction& gr : res.reactions)
        for (int c = 0; c < dim; ++c)
          if (gr.components[std::size_t(c)])
            f << gr.group << "," << (gr.support ? "support" : "force") << "," << kAxis[c] << ","
              << gr.pm[std::size_t(c)] << "," << gr.fem[std::size_t(c)] << ","
              << relative_error(gr.pm[std::size_t(c)], gr.fem[std::size_t(c)]) << "\n";
      if (!f)
        throw pm::OutputError("validate static: cannot write " + path("static_reactions.csv"));
    }
    rec.tables.push_back(Table{"static_reactions",
                               "Reactions of every loaded group [N] (support: the supports' "
                               "force on the group; force: the applied load)",
                               "static_reactions.csv", "static"});
    if (res.hole && res.hole->heywood) {
      const HoleConcentration& hc = *res.hole;
      std::vector<std::size_t> order(hc.r.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
      std::sort(order.begin(), order.end(), [&](auto p, auto q) { return hc.r[p] < hc.r[q]; });
      std::vector<double> ra, pm_k, fem_k, kir;
      for (std::size_t k : order) {
        const double q = (hc.a / hc.r[k]) * (hc.a / hc.r[k]);
        ra.push_back(hc.r[k] / hc.a);
        pm_k.push_back(hc.s_pm[k] / hc.sigma_net_pm);
        fem_k.push_back(hc.s_fem[k] / hc.sigma_net_fem);
        // Kirsch (infinite plate) in net-section units: (1 + q/2 + 3 q^2/2)(1 - d/W).
        kir.push_back((1 + 0.5 * q + 1.5 * q * q) * (1 - hc.d / hc.W));
      }
      write_csv(path("static_ligament.csv"),
                {"r_over_a", "pm_over_sigma_net", "fem_over_sigma_net", "kirsch_infinite"},
                {ra, pm_k, fem_k, kir});
      rec.series.push_back(Series{"static_ligament",
                                  "Stress along the load on the ligament over sigma_net; "
                                  "K_tn PM " +
                                      fmt(hc.kt_pm, 4) + ", FEM " + fmt(hc.kt_fem, 4) +
                                      ", Howland " + fmt(hc.kt_howland, 4),
                                  "static_ligament.csv",
                                  "r_over_a",
                                  {"pm_over_sigma_net", "fem_over_sigma_net", "kirsch_infinite"},
                                  "r / a",
                                  "sigma / sigma_net",
                                  false,
                                  false,
                                  "static"});
    }
    write_summary(opt.out_dir, rec);
  }
  return res;
}

} // namespace validation
