#include "network_elasticity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "elastic_constants.hpp"

namespace bridge {

BondSum network_bond_sum(const pm::Model& model, const pm::State& state, double volume,
                         const std::vector<char>* include) {
  if (!(volume > 0))
    throw std::invalid_argument("network bond sum: the volume must be positive");
  const pm::Particles& p = state.particles;
  const pm::BondSlots& s = state.slots;
  BondSum sum;
  sum.dim = p.dim;
  sum.volume = volume;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t at = s.slot(i, k);
      const int c = s.bond_class[at];
      if (c == 0 || (include && !(*include)[i]))
        continue;
      const pm::BondClass& bc = model.classes.classes[c];
      const std::uint32_t j = s.neighbour[at];
      Eigen::Vector3d R = Eigen::Vector3d::Zero();
      for (int d = 0; d < p.dim; ++d)
        R[d] = p.x[d][j] - p.x[d][i];
      const double sc = s.scale(at), w = s.weight(at);
      pm::PowerLaw law = bc.law;
      law.G = w * std::pow(sc, law.p + 1) * bc.law.G;
      law.H = w * std::pow(sc, law.q + 1) * bc.law.H;
      sum.R.push_back(R);
      sum.law.push_back(law);
      sum.rest.push_back(sc * bc.rest_length);
      const double critical = std::min(bc.break_length, bc.law.peak_distance());
      sum.critical.push_back(sc * critical);
      sum.shell.push_back(bc.shell);
      sum.critical_is_peak.push_back(bc.break_length >= bc.law.peak_distance());
    }
  return sum;
}

std::vector<Eigen::Vector3d> loading_directions(int dim) {
  std::vector<Eigen::Vector3d> out;
  if (dim == 2) {
    for (int k = 0; k < 6; ++k) {
      const double th = k * M_PI / 6.0;
      out.emplace_back(std::cos(th), std::sin(th), 0.0);
    }
    return out;
  }
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(0, 1, phi), Eigen::Vector3d(0, 1, -phi), Eigen::Vector3d(1, phi, 0),
        Eigen::Vector3d(1, -phi, 0), Eigen::Vector3d(phi, 0, 1), Eigen::Vector3d(-phi, 0, 1)})
    out.push_back(v.normalized());
  return out;
}

NetworkElasticity affine_network_elasticity(const pm::Model& model, const pm::State& state,
                                            double volume, const std::vector<char>* include) {
  const BondSum sum = network_bond_sum(model, state, volume, include);
  if (sum.R.empty())
    throw std::invalid_argument("network elasticity: the model has no intact bond");
  NetworkElasticity out;
  out.C = cauchy_born(sum, Eigen::Matrix3d::Zero()).tangent;
  out.volume = volume;
  out.direction = loading_directions(sum.dim);
  for (const Eigen::Vector3d& n : out.direction)
    out.E.push_back(directional_young(out.C, n));
  double mean = 0;
  for (double e : out.E)
    mean += e;
  out.E_mean = mean / double(out.E.size());
  for (double e : out.E)
    out.E_spread = std::max(out.E_spread, std::abs(e - out.E_mean) / out.E_mean);
  if (sum.dim == 2) {
    out.nu = out.C(0, 1) / (0.5 * (out.C(0, 0) + out.C(1, 1)));
  } else {
    const double c11 = (out.C(0, 0) + out.C(1, 1) + out.C(2, 2)) / 3.0;
    const double c12 = (out.C(0, 1) + out.C(0, 2) + out.C(1, 2)) / 3.0;
    out.nu = c12 / (c11 + c12); // lambda = C12, lambda + 2 mu = C11: nu = lambda / (2(lambda + mu))
  }
  return out;
}

} // namespace bridge
