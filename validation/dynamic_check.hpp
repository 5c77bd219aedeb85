// A slow dynamic run as a cross-check of the static elastic test: a small hex2d specimen of
// the material is built from a case text through pm::make_run_plan (the path every pm run
// takes) and stepped with the Simulation (velocity Verlet, no damping). The bottom row is
// held in y, the top row is given v_y(t), a triangle from 0 to v_max and back to 0 over the
// ramp time t_r = ramp_periods T_1 (T_1 = 2 L / c, c = sqrt(E / rho): the slowest axial
// mode), so the top moves by eps L; then the top is held for hold_periods T_1. The axial
// reaction on the top row (minus the net bond force on its y components) oscillates about
// the static value; its time average over the hold, after the first T_1 of it, gives
//   E_dyn = <F> / (A eps)
// to compare with the static E_eff of the same specimen (elastic_test.hpp, same A, eps).
#pragma once

#include <cstdint>
#include <string>

#include "bridge/lattice_material.hpp"

namespace validation {

struct DynamicCheck {
  double size_r0 = 0, strain = 0;
  std::size_t particles = 0;
  double dt = 0, period = 0, ramp_time = 0, end_time = 0; // [s]
  std::uint64_t steps = 0;
  double F_mean = 0, F_std = 0; // over the averaging window [N]
  double E_dyn = 0, E_static = 0, E_bridge = 0;
  double wall_s = 0;
  std::string case_text; // the generated case
};

DynamicCheck dynamic_elastic_check(const bridge::LatticeMaterial& m, double size_r0 = 16,
                                   double strain = 1e-4, double ramp_periods = 8,
                                   double hold_periods = 8);

} // namespace validation
