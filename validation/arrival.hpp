// Arrival times of a pulse at a probe and the window before the first reflection.
//
// Detector: the first time the signal reaches `fraction` of its peak (the peak: the sample
// of largest |s| in the window, with its sign), linearly interpolated between the two
// samples around the crossing. Applied to the loading history it gives the reference time
// t_ref (a sin^2 pulse of duration T: T/4 at fraction 1/2), so the travel time to a probe at
// distance d is t_arrival - t_ref and the measured speed d / (t_arrival - t_ref).
//
// Window: a pulse leaves the loaded face of a rectangle; the first wave other than the
// direct one to reach a probe is the P wave from the face reflected by another boundary.
// For the opposite face (at distance L) its path is L + (L - d) = 2 L - d; for a side wall,
// the earliest influence comes from the loaded face's corner (the front runs along the wall
// and radiates from there), path sqrt(d^2 + s^2) with s the probe's distance to the wall
// along the face. The window ends at the smallest of these paths over c_L.
#pragma once

#include <vector>

namespace validation {

struct Arrival {
  bool found = false;    // a crossing exists in the window
  bool resolved = false; // the peak lies inside the window (the signal falls after it)
  double time = 0;       // [s]
  double peak = 0;       // signed peak value
  double peak_time = 0;  // [s]
};

// t ascending; samples with t > t_end are ignored.
Arrival detect_arrival(const std::vector<double>& t, const std::vector<double>& s, double fraction,
                       double t_end);

// A rectangle [lo, hi] loaded on one face: axis 0 (x) or 1 (y), side -1 (the lo face) or +1.
struct LoadedFace {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  int axis = 1;
  int side = -1;
  // Distance from the loaded face along the inward normal [m].
  double depth(const double p[2]) const;
};

// End of the reflection-free window at point p [s] for P speed c_L [m/s].
double reflection_window(const LoadedFace& face, const double p[2], double c_L);

// Linear interpolation of (t_src, s_src) at t (constant beyond the ends).
std::vector<double> interpolate(const std::vector<double>& t_src, const std::vector<double>& s_src,
                                const std::vector<double>& t);

// sqrt(sum (a - b)^2 / sum b^2) over the samples with t <= t_end (0 if b vanishes there).
double relative_l2(const std::vector<double>& t, const std::vector<double>& a,
                   const std::vector<double>& b, double t_end);

// Least-squares line t = t0 + d / c through (d_i, t_i); returns c [m/s] (0 if < 2 points).
double fit_speed(const std::vector<double>& d, const std::vector<double>& t);

} // namespace validation
