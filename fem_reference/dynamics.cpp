// Model<dim>::run_dynamic: explicit central differences with the lumped mass M,
//   a_n = M^-1 (f(t_n) - K u_n - C v_{n-1/2}),  v_{n+1/2} = v_{n-1/2} + dt a_n,
//   u_{n+1} = u_n + dt v_{n+1/2}        (v_{1/2} = v_0 + dt/2 a_0),
// prescribed DoFs follow u(t) exactly; C = alpha M + beta K (Rayleigh, lagged one half step).
// Stable for dt <= 2 / omega_max, omega_max^2 the largest eigenvalue of M^-1 K (undamped),
// estimated by power iteration on M^-1/2 K M^-1/2.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "fem_reference/detail/model.hpp"
#include "pm/errors.hpp"

namespace fem::detail {
namespace {

template <int dim> Point to_fem(const dealii::Point<dim>& p) {
  Point x{0, 0, 0};
  for (int d = 0; d < dim; ++d)
    x[d] = p[d];
  return x;
}

// Largest eigenvalue of M^-1 K [1/s^2] by power iteration on the symmetric M^-1/2 K M^-1/2
// from a fixed, non-smooth start vector (so every mode is present); Rayleigh quotient.
double largest_eigenvalue(const dealii::SparseMatrix<double>& K, const std::vector<double>& m,
                          unsigned iterations) {
  const auto n = static_cast<global_dof_index>(m.size());
  dealii::Vector<double> x(n), y(n);
  for (global_dof_index i = 0; i < n; ++i)
    x[i] = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i));
  x /= x.l2_norm();
  double lambda = 0;
  for (unsigned it = 0; it < iterations; ++it) {
    for (global_dof_index i = 0; i < n; ++i)
      y[i] = x[i] / std::sqrt(m[i]);
    K.vmult(x, y);
    for (global_dof_index i = 0; i < n; ++i)
      x[i] /= std::sqrt(m[i]);
    // x = A x_old; Rayleigh quotient x_old . A x_old with |x_old| = 1
    double dot = 0;
    for (global_dof_index i = 0; i < n; ++i)
      dot += x[i] * y[i] * std::sqrt(m[i]);
    lambda = dot;
    const double norm = x.l2_norm();
    if (!(norm > 0))
      break;
    x /= norm;
  }
  return lambda;
}

} // namespace

template <int dim> DynamicResult Model<dim>::run_dynamic(const DynamicOptions& opt) {
  if (!(opt.end_time > 0))
    throw pm::ModelError("fem dynamic: end_time must be positive");
  if (!stiffness_ready_)
    assemble_stiffness();
  const std::vector<double> m = lumped_mass();
  const auto n = dof_.n_dofs();
  DynamicResult res;

  const double lambda = largest_eigenvalue(K_, m, opt.power_iterations);
  // The Rayleigh quotient approaches lambda_max from below: keep a 1 % margin on omega.
  res.omega_max = 1.01 * std::sqrt(lambda);
  res.dt_bound = 2.0 / res.omega_max;
  double dt = opt.dt ? *opt.dt : opt.safety * res.dt_bound;
  if (!(dt > 0))
    throw pm::ModelError("fem dynamic: the time step must be positive");
  if (opt.dt && *opt.dt > res.dt_bound)
    throw pm::ModelError("fem dynamic: dt = " + std::to_string(*opt.dt) +
                         " s exceeds the stable bound " + std::to_string(res.dt_bound) + " s");
  const auto steps = static_cast<unsigned long>(std::ceil(opt.end_time / dt - 1e-9));
  dt = opt.end_time / static_cast<double>(steps); // land on end_time exactly
  res.dt = dt;
  res.steps = steps;

  // Initial state: prescribed displacements at t = 0, initial velocities on groups.
  dealii::Vector<double> v(n), v_old(n), Ku(n), f(n), a(n);
  u_ = 0;
  for (const auto& [i, val] : prescribed(0.0))
    u_[i] = val;
  for (const InitialVelocity& iv : problem_.initial_velocities) {
    if (!iv.value)
      throw pm::ModelError("fem dynamic: initial velocity without a value");
    const auto g = static_cast<std::size_t>(
        std::find(group_names_.begin(), group_names_.end(), iv.group) - group_names_.begin());
    for (auto i : group_dofs_[g])
      if (iv.components[dof_component_[i]])
        v[i] = iv.value(to_fem<dim>(support_[i]), 0.0)[dof_component_[i]];
  }
  std::vector<PointData<dim>> probes;
  for (const Point& p : opt.probes)
    probes.push_back(locate(p));
  const bool damped = opt.rayleigh_mass != 0 || opt.rayleigh_stiffness != 0;
  const bool loaded = !problem_.loads.empty();
  dealii::Vector<double> Kv(damped ? n : 0);
  // DoFs a load can reach (the loaded groups' DoFs): the work of the loads is summed there.
  std::vector<global_dof_index> load_dofs;
  for (const Load& load : problem_.loads) {
    const auto g = static_cast<std::size_t>(
        std::find(group_names_.begin(), group_names_.end(), load.group) - group_names_.begin());
    load_dofs.insert(load_dofs.end(), group_dofs_[g].begin(), group_dofs_[g].end());
  }
  std::sort(load_dofs.begin(), load_dofs.end());
  load_dofs.erase(std::unique(load_dofs.begin(), load_dofs.end()), load_dofs.end());
  std::vector<double> f_prev(load_dofs.size(), 0.0), u_prev(load_dofs.size(), 0.0);
  std::vector<double> m_inv(n);
  for (global_dof_index i = 0; i < n; ++i)
    m_inv[i] = 1.0 / m[i];
  // Support force on each constrained DoF, M a + K u - f, and its previous value and position.
  const auto nc = constrained_.size();
  std::vector<double> support(nc, 0.0), support_prev(nc, 0.0), uc_prev(nc, 0.0);

  double work = 0; // int (f + support) . du, trapezoidal in time [J]
  double next_sample = 0;
  unsigned frame = 0;
  const unsigned long progress_every = std::max<unsigned long>(1, steps / 100);
  const auto t0 = std::chrono::steady_clock::now();
  for (unsigned long step = 0;; ++step) {
    const double t = static_cast<double>(step) * dt;
    const bool last = step == steps;
    K_.vmult(Ku, u_);
    if (loaded)
      assemble_loads(t, f);
    if (damped)
      K_.vmult(Kv, v);
    // a_n and the half-step kick, fused (v holds v_{n-1/2}, or v_0 at n = 0).
    const double kick = step == 0 ? 0.5 * dt : dt;
    double* vp = v.begin();
    double* vo = v_old.begin();
    double* ap = a.begin();
    const double* kp = Ku.begin();
    const double* fp = f.begin();
    for (global_dof_index i = 0; i < n; ++i) {
      double force = fp[i] - kp[i];
      if (damped)
        force -= opt.rayleigh_mass * m[i] * vp[i] + opt.rayleigh_stiffness * Kv[i];
      ap[i] = force * m_inv[i];
      vo[i] = vp[i];
      vp[i] += kick * ap[i];
    }
    // Prescribed DoFs move to u(t_{n+1}); their acceleration is what that motion needs.
    const auto target = prescribed(t + dt);
    for (std::size_t c = 0; c < nc; ++c) {
      const auto [i, val] = target[c];
      const double vnext = (val - u_[i]) / dt;
      a[i] = (vnext - v_old[i]) / kick;
      if (!last)
        v[i] = vnext;
      support[c] = m[i] * a[i] + Ku[i] - f[i];
    }
    if (step > 0) {
      for (std::size_t c = 0; c < nc; ++c)
        work += 0.5 * (support_prev[c] + support[c]) * (u_[constrained_[c].first] - uc_prev[c]);
      for (std::size_t k = 0; k < load_dofs.size(); ++k)
        work += 0.5 * (f_prev[k] + f[load_dofs[k]]) * (u_[load_dofs[k]] - u_prev[k]);
    }
    support_prev = support;
    for (std::size_t c = 0; c < nc; ++c)
      uc_prev[c] = u_[constrained_[c].first];
    for (std::size_t k = 0; k < load_dofs.size(); ++k) {
      f_prev[k] = f[load_dofs[k]];
      u_prev[k] = u_[load_dofs[k]];
    }

    if (last || t >= next_sample - 0.5 * dt) {
      // v_n = (v_{n-1/2} + v_{n+1/2}) / 2; v_0 at n = 0; v_{n-1/2} + dt/2 a_n at the end.
      dealii::Vector<double> vn(v_old);
      if (last)
        vn.add(0.5 * dt, a);
      else if (step > 0) {
        vn += v;
        vn *= 0.5;
      }
      res.time.push_back(t);
      std::vector<ProbeSample> row;
      for (const auto& pd : probes)
        row.push_back({value_at(pd, u_), value_at(pd, vn), stress_at(pd, u_)});
      res.probes.push_back(std::move(row));
      dealii::Vector<double> r(n);
      for (std::size_t c = 0; c < nc; ++c)
        r[constrained_[c].first] = support[c];
      res.reactions.push_back(group_resultants(r));
      double kin = 0;
      for (global_dof_index i = 0; i < n; ++i)
        kin += 0.5 * m[i] * vn[i] * vn[i];
      res.kinetic.push_back(kin);
      res.strain.push_back(0.5 * (u_ * Ku));
      res.work.push_back(work);
      if (opt.sample_interval > 0)
        while (next_sample <= t + 0.5 * dt)
          next_sample += opt.sample_interval;
    }
    while (frame < opt.frame_times.size() && t >= opt.frame_times[frame] - 0.5 * dt) {
      if (opt.on_frame)
        opt.on_frame(t, frame);
      ++frame;
    }
    if (opt.on_progress && step % progress_every == 0)
      opt.on_progress(t, opt.end_time);
    if (step % 64 == 0 && !std::isfinite(u_.linfty_norm()))
      throw pm::InstabilityError("fem dynamic: non-finite displacement at t = " +
                                 std::to_string(t));
    if (last) {
      // reactions() afterwards: K u - f + M a is the support force on the constrained DoFs
      // and zero on the free ones.
      f_ = f;
      for (global_dof_index i = 0; i < n; ++i)
        inertia_[i] = m[i] * a[i];
      break;
    }
    u_.add(dt, v);
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.dof_updates_per_s =
      static_cast<double>(n) * static_cast<double>(steps) / std::max(res.wall_s, 1e-12);
  return res;
}

template DynamicResult Model<2>::run_dynamic(const DynamicOptions&);
template DynamicResult Model<3>::run_dynamic(const DynamicOptions&);

} // namespace fem::detail
