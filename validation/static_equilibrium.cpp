#include "validation/static_equilibrium.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include "bridge/bond_tangent.hpp"
#include "pm/errors.hpp"

namespace validation {
namespace {

const pm::Group& find_group(const pm::Model& model, const std::string& name) {
  for (const pm::Group& g : model.groups)
    if (g.name == name)
      return g;
  throw pm::ModelError("static equilibrium: no group named '" + name + "'", "group." + name);
}

// Rigid modes of the reference configuration (translations, rotations about the centroid),
// restricted to what the prescription leaves free; one dof pinned per free mode.
std::vector<long> rigid_mode_pins(const pm::Particles& p, int dim,
                                  const std::vector<std::uint8_t>& kind) {
  const std::size_t n = p.size();
  const long ndof = long(dim) * long(n);
  double c[3] = {0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    for (std::size_t i = 0; i < n; ++i)
      c[a] += p.x[a][i];
    c[a] /= double(n);
  }
  const int m = dim == 2 ? 3 : 6;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(ndof, m);
  for (std::size_t i = 0; i < n; ++i) {
    double X[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a)
      X[a] = p.x[a][i] - c[a];
    for (int a = 0; a < dim; ++a)
      M(long(dim * i + a), a) = 1.0;
    if (dim == 2) {
      M(long(2 * i), 2) = -X[1];
      M(long(2 * i + 1), 2) = X[0];
    } else { // rotation about axis e_k: omega x X
      for (int k = 0; k < 3; ++k) {
        const double w[3] = {k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
        M(long(3 * i), 3 + k) = w[1] * X[2] - w[2] * X[1];
        M(long(3 * i + 1), 3 + k) = w[2] * X[0] - w[0] * X[2];
        M(long(3 * i + 2), 3 + k) = w[0] * X[1] - w[1] * X[0];
      }
    }
  }
  for (int k = 0; k < m; ++k)
    M.col(k).normalize();
  // Modes whose restriction to the prescribed dofs vanishes: null space of M_P^T M_P.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  for (long d = 0; d < ndof; ++d)
    if (kind[std::size_t(d)] == 1)
      G += M.row(d).transpose() * M.row(d);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  std::vector<int> free_modes;
  for (int k = 0; k < m; ++k)
    if (es.eigenvalues()[k] <= 1e-12 * std::max(1.0, es.eigenvalues().maxCoeff()) ||
        es.eigenvalues()[k] <= 1e-12)
      free_modes.push_back(k);
  if (free_modes.empty())
    return {};
  // Columns of Z^T at the free dofs; pivoted QR picks dofs on which the free modes are
  // independent.
  std::vector<long> free_dofs;
  for (long d = 0; d < ndof; ++d)
    if (kind[std::size_t(d)] == 0)
      free_dofs.push_back(d);
  Eigen::MatrixXd Zt(long(free_modes.size()), long(free_dofs.size()));
  for (std::size_t k = 0; k < free_modes.size(); ++k) {
    const Eigen::VectorXd z = M * es.eigenvectors().col(free_modes[k]);
    for (std::size_t f = 0; f < free_dofs.size(); ++f)
      Zt(long(k), long(f)) = z[free_dofs[f]];
  }
  // Row-major: libgmsh instantiates ColPivHouseholderQR<MatrixXd> too, and the executable's
  // -march=native copy of that symbol would be interposed on gmsh's (static_validation.cpp).
  using QrMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::ColPivHouseholderQR<QrMatrix> qr(Zt);
  std::vector<long> pins;
  for (long k = 0; k < qr.rank(); ++k)
    pins.push_back(free_dofs[std::size_t(qr.colsPermutation().indices()[k])]);
  return pins;
}

} // namespace

double StaticResult::group_reaction(const pm::Model& model, const std::string& group, int c) const {
  double F = 0;
  for (std::uint32_t i : find_group(model, group).particles)
    F += reaction[std::size_t(dim) * i + std::size_t(c)];
  return F;
}

StaticResult solve_static(const pm::Model& model, const pm::State& state,
                          const std::vector<PrescribedDisplacement>& prescribed,
                          const StaticOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const pm::Particles& p = state.particles;
  const int dim = p.dim;
  const std::size_t n = p.size();
  const long ndof = long(dim) * long(n);
  if (prescribed.empty())
    throw pm::ModelError("static equilibrium: nothing is prescribed");

  StaticResult out;
  out.dim = dim;
  out.prescribed.assign(std::size_t(ndof), 0);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(ndof);
  for (const PrescribedDisplacement& pd : prescribed) {
    const pm::Group& g = find_group(model, pd.group);
    if (g.particles.empty())
      throw pm::ModelError("static equilibrium: group '" + pd.group + "' is empty",
                           "group." + pd.group);
    for (std::uint32_t i : g.particles) {
      const pm::Vec3 ui = pd.displacement(p.position(i));
      for (int c = 0; c < dim; ++c)
        if (pd.mask & (1u << c)) {
          out.prescribed[std::size_t(dim) * i + std::size_t(c)] = 1;
          u[long(dim * i + c)] = ui[c];
        }
    }
  }
  if (options.pin_rigid_modes)
    for (long d : rigid_mode_pins(p, dim, out.prescribed)) {
      out.prescribed[std::size_t(d)] = 2;
      ++out.pinned;
    }

  if (!options.initial_u.empty()) {
    if (options.initial_u.size() != std::size_t(ndof))
      throw pm::ModelError("static equilibrium: initial_u has " +
                           std::to_string(options.initial_u.size()) + " entries, expected " +
                           std::to_string(ndof));
    double shift[3] = {0, 0, 0};
    bool shifted[3] = {false, false, false};
    for (long d = 0; d < ndof; ++d)
      if (out.prescribed[std::size_t(d)] == 2 && !shifted[d % dim])
        shift[d % dim] = options.initial_u[std::size_t(d)], shifted[d % dim] = true;
    for (long d = 0; d < ndof; ++d)
      if (out.prescribed[std::size_t(d)] == 0)
        u[d] = options.initial_u[std::size_t(d)] - shift[d % dim];
  }

  std::vector<long> map(std::size_t(ndof), -1);
  long nf = 0;
  for (long d = 0; d < ndof; ++d)
    if (out.prescribed[std::size_t(d)] == 0)
      map[std::size_t(d)] = nf++;
  const bool direct =
      std::size_t(nf) <= (dim == 3 ? options.direct_max_dofs_3d : options.direct_max_dofs);
  out.solver = direct ? "SimplicialLDLT" : "CG + IncompleteCholesky";

  Eigen::VectorXd X(ndof);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c)
      X[long(dim * i + c)] = p.x[std::size_t(c)][i];

  // Round-off floor of the residual: a bond force is the difference of two terms of size
  // G / r^p = k r_rest / (q - p) <= k r_rest, each rounded to machine precision.
  // A bond of scales (s, w) has w k_c s r_c (pm/bond_slots.hpp): the largest w s bounds it.
  double term = 0;
  for (std::size_t c = 1; c < model.classes.classes.size(); ++c) {
    const pm::BondClass& bc = model.classes.classes[c];
    term = std::max(term, bc.law.stiffness(bc.rest_length) * bc.rest_length);
  }
  double ws_max = 1.0;
  if (!state.slots.rest_scale.empty() || !state.slots.stiffness_scale.empty())
    for (std::size_t s = 0; s < state.slots.bond_class.size(); ++s)
      if (state.slots.bond_class[s] != 0)
        ws_max = std::max(ws_max, state.slots.weight(s) * state.slots.scale(s));
  term *= ws_max;
  out.round_off_floor = 4.0 * std::numeric_limits<double>::epsilon() * term *
                        std::sqrt(double(std::max<long>(nf, 1)));

  const bool loaded = !options.external_force.empty();
  if (loaded && options.external_force.size() != std::size_t(ndof))
    throw pm::ModelError("static equilibrium: external_force has " +
                         std::to_string(options.external_force.size()) + " entries, expected " +
                         std::to_string(ndof));
  double load_norm = 0;
  for (double f : options.external_force)
    load_norm += f * f;
  load_norm = std::sqrt(load_norm);

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
  bridge::BondSystem sys;
  for (int it = 0;; ++it) {
    sys = bridge::assemble_bond_system(state.slots, model.classes, dim, n, X, u, true);
    if (loaded)
      for (long d = 0; d < ndof; ++d)
        sys.force[d] += options.external_force[std::size_t(d)];
    Eigen::VectorXd R(nf);
    double fp2 = 0;
    for (long d = 0; d < ndof; ++d) {
      if (map[std::size_t(d)] >= 0)
        R[map[std::size_t(d)]] = sys.force[d];
      else if (out.prescribed[std::size_t(d)] == 1)
        fp2 += sys.force[d] * sys.force[d];
    }
    out.residual = R.norm();
    out.reaction_norm = std::sqrt(fp2);
    const double reference = std::max(out.reaction_norm, load_norm);
    out.residual_history.push_back(out.residual);
    if (!std::isfinite(out.residual))
      throw pm::InstabilityError("static equilibrium: non-finite residual at Newton step " +
                                 std::to_string(it));
    if (out.residual <= options.rtol * reference || out.residual <= options.atol ||
        out.residual <= out.round_off_floor ||
        (it > 1 && out.residual > 0.5 * out.residual_history[std::size_t(it - 1)] &&
         out.residual <= 1e-8 * reference)) {
      out.converged = true;
      break;
    }
    if (it == options.max_iterations)
      break;
    std::vector<Eigen::Triplet<double>> tf;
    tf.reserve(std::size_t(sys.K.nonZeros()));
    for (int col = 0; col < sys.K.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator e(sys.K, col); e; ++e) {
        const long r = map[std::size_t(e.row())], cc = map[std::size_t(e.col())];
        if (r >= 0 && cc >= 0)
          tf.emplace_back(r, cc, e.value());
      }
    Eigen::SparseMatrix<double> Kff(nf, nf);
    Kff.setFromTriplets(tf.begin(), tf.end());
    Eigen::VectorXd du;
    if (direct) {
      if (!analysed) {
        ldlt.analyzePattern(Kff);
        analysed = true;
      }
      ldlt.factorize(Kff);
      if (ldlt.info() != Eigen::Success)
        throw pm::InstabilityError(
            "static equilibrium: the tangent stiffness is singular (a free part of the specimen "
            "not held by any bond or prescription?)");
      du = ldlt.solve(R);
    } else {
      Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                               Eigen::IncompleteCholesky<double>>
          cg;
      cg.setTolerance(options.cg_tolerance);
      cg.setMaxIterations(long(20 * std::sqrt(double(nf))) + 1000);
      cg.compute(Kff);
      if (cg.info() != Eigen::Success)
        throw pm::InstabilityError("static equilibrium: preconditioner set-up failed");
      du = cg.solve(R);
      out.linear_iterations += cg.iterations();
    }
    for (long d = 0; d < ndof; ++d)
      if (map[std::size_t(d)] >= 0)
        u[d] += du[map[std::size_t(d)]];
    out.iterations = it + 1;
  }
  if (!out.converged) {
    std::ostringstream m;
    m << "static equilibrium: Newton did not converge in " << options.max_iterations
      << " steps (|R| = " << out.residual << " N, |reactions| = " << out.reaction_norm << " N)";
    throw pm::InstabilityError(m.str());
  }
  out.u.assign(u.data(), u.data() + ndof);
  out.reaction.assign(std::size_t(ndof), 0.0);
  double pin2 = 0;
  for (long d = 0; d < ndof; ++d)
    if (out.prescribed[std::size_t(d)] != 0) {
      out.reaction[std::size_t(d)] = -sys.force[d];
      if (out.prescribed[std::size_t(d)] == 2)
        pin2 += sys.force[d] * sys.force[d];
    }
  out.pinned_reaction = std::sqrt(pin2);
  out.energy = sys.energy;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

} // namespace validation
