#include "validation/fem_comparison.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "bridge/forward_report.hpp"
#include "fem_reference/elastic_model.hpp"

namespace validation {

FemComparison compare_with_fem(const ElasticTestResult& test, double boundary_layer,
                               const FemOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const bridge::LatticeMaterial& m = test.spec.material;
  const int dim = test.dim, a = test.spec.axis;
  const std::size_t ua = std::size_t(a);
  FemComparison out;
  out.boundary_layer = boundary_layer;

  fem::Problem prob;
  prob.dim = dim;
  prob.plane = fem::PlaneModel::PlaneStress;
  prob.thickness = dim == 2 ? m.thickness : 1.0;
  prob.mesh.kind = fem::MeshSpec::Kind::Box;
  std::array<double, 3> lo{}, hi{};
  for (std::size_t d = 0; d < std::size_t(dim); ++d) {
    if (d == ua) {
      lo[d] = test.lo[d];
      hi[d] = test.hi[d];
    } else { // nominal lateral breadth, centred on the particles
      const double pad = 0.5 * (test.nominal[d] - (test.hi[d] - test.lo[d]));
      lo[d] = test.lo[d] - pad;
      hi[d] = test.hi[d] + pad;
    }
    prob.mesh.lo[d] = lo[d];
    prob.mesh.hi[d] = hi[d];
    prob.mesh.cells[d] =
        unsigned(std::clamp(int(std::lround((hi[d] - lo[d]) / m.r0 * options.cells_per_r0)), 2,
                            options.max_cells_per_axis));
  }
  const bridge::ForwardReport fr = bridge::forward_report(m);
  std::ostringstream desc;
  desc.precision(6);
  if (dim == 2) {
    out.E_in = fr.plate->E;
    out.nu_in = fr.plate->nu;
    prob.materials = {fem::Material::isotropic(out.E_in, out.nu_in, m.density)};
    desc << "isotropic plane stress E = " << out.E_in << " Pa, nu = " << out.nu_in;
  } else {
    const auto& c = *fr.cubic;
    out.E_in = c.E100;
    out.nu_in = c.nu100;
    prob.materials = {fem::Material::cubic(c.C11, c.C12, c.C44, m.density)};
    desc << "cubic C11 = " << c.C11 << ", C12 = " << c.C12 << ", C44 = " << c.C44
         << " Pa (E100 = " << c.E100 << " Pa, nu100 = " << c.nu100 << ")";
  }
  out.material = desc.str();
  auto face = [ua](double v) {
    return [ua, v](const fem::Point& x, double tol) { return std::abs(x[ua] - v) <= tol; };
  };
  prob.groups = {{"grip_lo", face(lo[ua]), fem::Group::Select::Faces},
                 {"grip_hi", face(hi[ua]), fem::Group::Select::Faces}};
  const double c_a = 0.5 * (test.lo[ua] + test.hi[ua]);
  const double eps = test.spec.strain;
  std::array<bool, 3> comps{false, false, false};
  comps[ua] = true;
  auto affine = [ua, c_a, eps](const fem::Point& x, double) {
    fem::Vector u{0, 0, 0};
    u[ua] = eps * (x[ua] - c_a);
    return u;
  };
  prob.dirichlet = {{"grip_lo", comps, affine}, {"grip_hi", comps, affine}};

  fem::Discretisation disc;
  disc.degree = options.degree;
  auto model = fem::make_model(prob, disc);
  fem::StaticOptions so;
  so.relative_tolerance = 1e-12;
  const fem::SolveStats st = model->solve_static(so);
  out.solver = st.solver;
  out.cells = model->mesh_stats().cells;
  out.dofs = model->mesh_stats().dofs;
  for (const fem::Reaction& r : model->reactions())
    if (r.group == "grip_hi")
      out.F_fem += 0.5 * r.force[ua];
    else if (r.group == "grip_lo")
      out.F_fem -= 0.5 * r.force[ua];
  out.E_fit = out.E_in * test.F / out.F_fem;

  // FEM displacement at the particles (queries nudged inside the box by 1e-9 of its size).
  const std::size_t n = test.particles;
  out.u_fem.resize(n);
  out.u_pm.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    fem::Point x{0, 0, 0};
    for (std::size_t d = 0; d < std::size_t(dim); ++d) {
      const double e = 1e-9 * (hi[d] - lo[d]);
      x[d] = std::clamp(test.X[std::size_t(dim) * i + d], lo[d] + e, hi[d] - e);
    }
    out.u_fem[i] = model->displacement(x);
    for (std::size_t d = 0; d < std::size_t(dim); ++d)
      out.u_pm[i][d] = test.solve.u[std::size_t(dim) * i + d];
  }
  // Free rigid modes: lateral translations, and in 3-D the rotation about the axis.
  const int nmodes = dim == 2 ? 1 : 3;
  Eigen::MatrixXd B(long(dim) * long(n), nmodes);
  Eigen::VectorXd dvec(long(dim) * long(n));
  B.setZero();
  double cen[3] = {0, 0, 0};
  for (std::size_t d = 0; d < std::size_t(dim); ++d)
    cen[d] = 0.5 * (lo[d] + hi[d]);
  {
    int k = 0;
    for (int d = 0; d < dim; ++d)
      if (d != a) {
        for (std::size_t i = 0; i < n; ++i)
          B(long(dim) * long(i) + d, k) = 1.0;
        ++k;
      }
    if (dim == 3) { // rotation about the axis: e_a x (X - c)
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (std::size_t i = 0; i < n; ++i) {
        B(long(3 * i) + b, k) = -(test.X[3 * i + std::size_t(c)] - cen[c]);
        B(long(3 * i) + c, k) = test.X[3 * i + std::size_t(b)] - cen[b];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d)
      dvec[long(dim) * long(i) + d] = out.u_pm[i][std::size_t(d)] - out.u_fem[i][std::size_t(d)];
  // Row-major: libgmsh has its own ColPivHouseholderQR<MatrixXd>, which the executable's
  // -march=native copy would replace (static_validation.cpp).
  using QrMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::VectorXd coef = QrMatrix(B).colPivHouseholderQr().solve(dvec);
  const Eigen::VectorXd rigid = B * coef;
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d)
      out.u_pm[i][std::size_t(d)] -= rigid[long(dim) * long(i) + d];

  auto measure = [&](bool interior_only) {
    DisplacementError e;
    double dd = 0, uu = 0, dmax = 0, umax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (interior_only) {
        bool inside = true;
        for (std::size_t d = 0; d < std::size_t(dim); ++d) {
          const double x = test.X[std::size_t(dim) * i + d];
          inside = inside && x - lo[d] > boundary_layer && hi[d] - x > boundary_layer;
        }
        if (!inside)
          continue;
      }
      double di = 0, ui = 0;
      for (std::size_t d = 0; d < std::size_t(dim); ++d) {
        const double diff = out.u_pm[i][d] - out.u_fem[i][d];
        di += diff * diff;
        ui += out.u_fem[i][d] * out.u_fem[i][d];
      }
      dd += di;
      uu += ui;
      dmax = std::max(dmax, std::sqrt(di));
      umax = std::max(umax, std::sqrt(ui));
      ++e.points;
    }
    e.l2 = uu > 0 ? std::sqrt(dd / uu) : 0;
    e.max = umax > 0 ? dmax / umax : 0;
    return e;
  };
  out.all = measure(false);
  out.interior = measure(true);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

} // namespace validation
