#include "wave_speeds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "voigt.hpp"

namespace bridge {

WaveSpeeds wave_speeds(const Eigen::MatrixXd& C, double rho, const Eigen::Vector3d& n_in) {
  if (!(rho > 0))
    throw std::invalid_argument("density must be positive");
  const int dim = C.rows() == 3 ? 2 : 3;
  const Eigen::Vector3d n = n_in.normalized();
  auto voigt_index = [dim](int i, int j) {
    for (int I = 0; I < voigt_size(dim); ++I) {
      const auto [a, b] = voigt_pair(dim, I);
      if ((a == i && b == j) || (a == j && b == i))
        return I;
    }
    return -1;
  };
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(dim, dim);
  for (int i = 0; i < dim; ++i)
    for (int k = 0; k < dim; ++k)
      for (int j = 0; j < dim; ++j)
        for (int l = 0; l < dim; ++l)
          gamma(i, k) += C(voigt_index(i, j), voigt_index(k, l)) * n[j] * n[l];
  gamma /= rho;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gamma);
  const Eigen::VectorXd c2 = es.eigenvalues();
  // The longitudinal mode: eigenvector with the largest projection on n.
  int il = 0;
  double best = -1;
  for (int m = 0; m < dim; ++m) {
    const double proj = std::abs(es.eigenvectors().col(m).dot(n.head(dim)));
    if (proj > best) {
      best = proj;
      il = m;
    }
  }
  auto speed = [](double v) { return v > 0 ? std::sqrt(v) : 0.0; };
  WaveSpeeds w;
  w.direction = n;
  w.longitudinal = speed(c2[il]);
  std::vector<double> t;
  for (int m = 0; m < dim; ++m)
    if (m != il)
      t.push_back(speed(c2[m]));
  std::sort(t.begin(), t.end());
  w.transverse_slow = t.front();
  w.transverse_fast = t.back();
  return w;
}

} // namespace bridge
