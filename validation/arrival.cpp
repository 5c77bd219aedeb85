#include "validation/arrival.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace validation {

Arrival detect_arrival(const std::vector<double>& t, const std::vector<double>& s, double fraction,
                       double t_end) {
  Arrival a;
  std::size_t n = 0;
  while (n < t.size() && n < s.size() && t[n] <= t_end)
    ++n;
  if (n < 2)
    return a;
  std::size_t ipk = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (std::abs(s[i]) > std::abs(s[ipk]))
      ipk = i;
  a.peak = s[ipk];
  a.peak_time = t[ipk];
  if (a.peak == 0)
    return a;
  const double level = fraction * a.peak; // signed: the crossing in the peak's direction
  const double sgn = a.peak > 0 ? 1 : -1;
  for (std::size_t i = 1; i <= ipk; ++i) {
    if (sgn * s[i] >= sgn * level) {
      const double s0 = s[i - 1], s1 = s[i];
      const double w = s1 != s0 ? (level - s0) / (s1 - s0) : 1;
      a.time = t[i - 1] + std::clamp(w, 0.0, 1.0) * (t[i] - t[i - 1]);
      a.found = true;
      break;
    }
  }
  // Resolved: the peak is not the window's last samples and the signal has fallen below
  // 90 % of it by the window's end (so the true peak is not still to come).
  a.resolved = a.found && ipk + 2 < n && sgn * s[n - 1] < 0.9 * std::abs(a.peak);
  return a;
}

double LoadedFace::depth(const double p[2]) const {
  return side < 0 ? p[axis] - lo[axis] : hi[axis] - p[axis];
}

double reflection_window(const LoadedFace& f, const double p[2], double c_L) {
  const int a = f.axis, b = 1 - f.axis;
  const double length = f.hi[a] - f.lo[a];
  const double d = f.depth(p);
  double path = 2 * length - d; // off the opposite face
  for (double wall : {f.lo[b], f.hi[b]}) {
    const double s = std::abs(p[b] - wall);
    path = std::min(path, std::hypot(d, s)); // from the loaded face's corner at that wall
  }
  return path / c_L;
}

std::vector<double> interpolate(const std::vector<double>& ts, const std::vector<double>& ss,
                                const std::vector<double>& t) {
  std::vector<double> out(t.size(), 0);
  if (ts.empty())
    return out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto it = std::upper_bound(ts.begin(), ts.end(), t[i]);
    if (it == ts.begin()) {
      out[i] = ss.front();
    } else if (it == ts.end()) {
      out[i] = ss.back();
    } else {
      const std::size_t k = it - ts.begin();
      const double w = (t[i] - ts[k - 1]) / (ts[k] - ts[k - 1]);
      out[i] = ss[k - 1] + w * (ss[k] - ss[k - 1]);
    }
  }
  return out;
}

double relative_l2(const std::vector<double>& t, const std::vector<double>& a,
                   const std::vector<double>& b, double t_end) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < t.size() && t[i] <= t_end; ++i) {
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
  }
  return den > 0 ? std::sqrt(num / den) : 0;
}

double fit_speed(const std::vector<double>& d, const std::vector<double>& t) {
  const std::size_t n = std::min(d.size(), t.size());
  if (n < 2)
    return 0;
  double md = 0, mt = 0;
  for (std::size_t i = 0; i < n; ++i)
    md += d[i], mt += t[i];
  const double nd = static_cast<double>(n);
  md /= nd, mt /= nd;
  double sdd = 0, sdt = 0;
  for (std::size_t i = 0; i < n; ++i)
    sdd += (d[i] - md) * (d[i] - md), sdt += (d[i] - md) * (t[i] - mt);
  return sdt > 0 ? sdd / sdt : 0; // slope dt/dd = 1/c
}

} // namespace validation
