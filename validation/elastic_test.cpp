#include "validation/elastic_test.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bridge/forward_report.hpp"
#include "pm/shapes.hpp"

namespace validation {

double layer_spacing(pm::LatticeKind kind, double r0, int axis) {
  if (kind == pm::LatticeKind::Hex2D)
    return axis == 0 ? 0.5 * r0 : std::sqrt(3.0) / 2.0 * r0;
  return r0 / std::sqrt(3.0); // a / 2 with a = 2 r0 / sqrt(3)
}

ElasticTestResult run_elastic_test(const ElasticSpecimen& spec, const StaticOptions& options) {
  const bridge::LatticeMaterial& m = spec.material;
  bridge::validate(m);
  const int dim = pm::lattice_dim(m.lattice);
  if (spec.axis < 0 || spec.axis >= dim)
    throw std::invalid_argument("elastic test: axis must be x, y" +
                                std::string(dim == 3 ? " or z" : "") + " for " +
                                pm::to_string(m.lattice));
  if (!(std::abs(spec.strain) > 0 && std::abs(spec.strain) < 0.05))
    throw std::invalid_argument("elastic test: |strain| must lie in (0, 0.05)");
  const double r0 = m.r0;
  const double size_r0[3] = {spec.width_r0, spec.height_r0,
                             spec.depth_r0 > 0 ? spec.depth_r0 : spec.width_r0};
  ElasticTestResult out;
  out.spec = spec;
  out.dim = dim;
  // The box: whole layers, so the nominal extents are what was asked to within a layer.
  pm::Vec3 hi{0, 0, 0};
  if (m.lattice == pm::LatticeKind::Hex2D) {
    const double h = std::sqrt(3.0) / 2.0 * r0;
    const int nx = std::max(3, int(std::lround(size_r0[0])));
    const int ny = std::max(2, int(std::lround(size_r0[1] * r0 / h)));
    out.layers = {nx, ny, 0};
    hi = {(nx - 0.25) * r0, (ny - 1) * h + 0.25 * h, 0}; // nx sites on every row
  } else {
    const double s = layer_spacing(m.lattice, r0, 0);
    for (int d = 0; d < 3; ++d) {
      int nl = std::max(2, int(std::lround(size_r0[d] * r0 / s)));
      nl += nl % 2; // even: both sublattices have the same count
      out.layers[std::size_t(d)] = nl;
      hi[d] = (nl - 1) * s + 0.25 * s;
    }
  }
  if (std::min(out.layers[0], out.layers[1]) < 2)
    throw std::invalid_argument("elastic test: specimen too small");
  out.built = pm::build_model(bridge::single_phase_model_spec(m, pm::make_box(dim, {0, 0, 0}, hi)));
  out.built.model.classes.finalize();
  const pm::Particles& p = out.built.state.particles;
  const std::size_t n = p.size();
  out.particles = n;
  out.X.resize(std::size_t(dim) * n);
  for (int d = 0; d < dim; ++d) {
    out.lo[std::size_t(d)] = 1e300;
    out.hi[std::size_t(d)] = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      out.X[std::size_t(dim) * i + std::size_t(d)] = p.x[std::size_t(d)][i];
      out.lo[std::size_t(d)] = std::min(out.lo[std::size_t(d)], p.x[std::size_t(d)][i]);
      out.hi[std::size_t(d)] = std::max(out.hi[std::size_t(d)], p.x[std::size_t(d)][i]);
    }
    out.nominal[std::size_t(d)] =
        out.hi[std::size_t(d)] - out.lo[std::size_t(d)] + layer_spacing(m.lattice, r0, d);
  }
  const int a = spec.axis;
  const std::size_t ua = std::size_t(a);
  // Grips: hex along x takes the first / last particle of every row (two x positions r0/2
  // apart), hex along y one row; bcc the two end layers (a/2 apart), so that both simple-cubic
  // sublattices are held (a single layer holds one sublattice only, and the next layer's
  // edge sites then hang on two diagonal bonds).
  const double tol = m.lattice == pm::LatticeKind::Hex2D
                         ? (a == 0 ? 0.75 * r0 : 0.5 * layer_spacing(m.lattice, r0, a))
                         : 1.5 * layer_spacing(m.lattice, r0, a);
  pm::Group glo{"grip_lo", {}}, ghi{"grip_hi", {}};
  out.grip.assign(n, 0);
  double mean_lo = 0, mean_hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xa = p.x[ua][i];
    if (xa <= out.lo[ua] + tol) {
      glo.particles.push_back(std::uint32_t(i));
      out.grip[i] = 1;
      mean_lo += xa;
    } else if (xa >= out.hi[ua] - tol) {
      ghi.particles.push_back(std::uint32_t(i));
      out.grip[i] = 2;
      mean_hi += xa;
    }
  }
  mean_lo /= double(glo.particles.size());
  mean_hi /= double(ghi.particles.size());
  out.grip_length = mean_hi - mean_lo;
  out.built.model.groups.push_back(glo);
  out.built.model.groups.push_back(ghi);

  const double c_a = 0.5 * (out.lo[ua] + out.hi[ua]);
  const double eps = spec.strain;
  auto affine = [a, c_a, eps](const pm::Vec3& X) {
    pm::Vec3 u{0, 0, 0};
    u[a] = eps * (X[a] - c_a);
    return u;
  };
  const std::uint8_t mask = std::uint8_t(1u << a);
  out.solve = solve_static(out.built.model, out.built.state,
                           {{"grip_lo", mask, affine}, {"grip_hi", mask, affine}}, options);

  out.area = dim == 2 ? m.thickness : 1.0;
  for (int d = 0; d < dim; ++d)
    if (d != a)
      out.area *= out.nominal[std::size_t(d)];
  out.F_hi = out.solve.group_reaction(out.built.model, "grip_hi", a);
  out.F_lo = -out.solve.group_reaction(out.built.model, "grip_lo", a);
  out.F = 0.5 * (out.F_hi + out.F_lo);
  out.E_eff = out.F / (out.area * eps);
  out.E_energy = 2.0 * out.solve.energy / (eps * eps * out.grip_length * out.area);

  // Lateral contraction in the middle half.
  int lateral_count = 0;
  for (int d = 0; d < dim; ++d) {
    if (d == a)
      continue;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(p.x[ua][i] - c_a) > 0.25 * out.grip_length)
        continue;
      const double xd = p.x[std::size_t(d)][i];
      const double ud = out.solve.u[std::size_t(dim) * i + std::size_t(d)];
      sx += xd;
      sy += ud;
      sxx += xd * xd;
      sxy += xd * ud;
      cnt += 1;
    }
    const double slope = (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx);
    out.nu_lateral[std::size_t(d)] = -slope / eps;
    out.nu_eff += out.nu_lateral[std::size_t(d)];
    ++lateral_count;
  }
  out.nu_eff /= lateral_count;
  out.E_bridge = bridge::young_modulus(m);
  out.nu_bridge = bridge::poisson_ratio(m);
  return out;
}

} // namespace validation
