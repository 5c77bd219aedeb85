// `pmfrag validate waves`: a pulse on one face of a hex2d rectangle, run by the engine and by
// the FEM elastodynamic solver with the same loading history; probe histories overlaid, P-
// and S-wave arrivals against the analytic speeds, the PM-FEM L2 difference before the first
// reflection, and the lattice dispersion seen by the pulse (doc/validation.md).
//
// The case: one phase with its own bond type, a rectangle, one [[boundary]] of type
// velocity (or acceleration) on a group lying on one face (the pulse: the velocity returns to
// zero), point [[probe]]s inside. The velocity component along the face's inward normal
// launches the P wave, the tangential one the S wave; each is recorded as the probe
// velocity along the normal (P) and along the face (S). On the specimen's mirror line both
// are separate by symmetry (a pure P load gives no tangential velocity there, and vice versa).
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "pm/case/case_file.hpp"
#include "validation/arrival.hpp"
#include "validation/lattice_dispersion.hpp"
#include "validation/report_record.hpp"

namespace validation {

struct WaveOptions {
  std::string out_dir;           // empty: write nothing
  int threads = 0;               // engine threads and deal.II's limit; 0: the defaults
  double fem_mesh_size = 0;      // FEM element size [m]; 0: r0 (the pulse's S wavelength in
                                 // the shipped case is then ~14 cells; 2 r0 is too coarse)
  unsigned fem_degree = 1;       // Q1 or Q2
  double fraction = 0.5;         // detector: first crossing of fraction x peak
  double speed_tolerance = 0.02; // arrival speed vs analytic (issue 8, section 4)
  double l2_tolerance = 0.03;    // relative L2 of PM - FEM before the first reflection
                                 // (measured 0.5 .. 1.4 % on the shipped cases)
};

// One wave (P or S) at one probe, from one model.
struct WaveArrival {
  Arrival arrival;
  double speed = 0; // depth / (t_arrival - t_ref) [m/s]
};

struct ProbeHistory {
  std::string name;
  double point[2] = {0, 0};   // the case's probe point [m] (where the FEM samples)
  std::size_t particle = 0;   // the PM particle nearest to it at t = 0
  double particle_offset = 0; // its distance from the point [m]
  double depth = 0;           // distance from the loaded face [m]
  double window_end = 0;      // first reflection reaches the probe [s]
  std::vector<double> pm_L, pm_T, fem_L, fem_T; // velocities [m/s] on the PM sample times
  WaveArrival pm_P, pm_S, fem_P, fem_S;
  double l2_L = 0, l2_T = 0; // relative L2, t <= window_end
  bool l2_T_valid = false;   // the S pulse has arrived within the window (FEM)
};

struct DispersionSummary {
  HexSprings springs;
  double angle = 0;                            // pulse direction from the rows (x) [rad]
  double lambda_1pct_L = 0, lambda_1pct_T = 0; // [m] shortest wavelength within 1 %
  PulseSpectrum spectrum_L, spectrum_T;        // of the two loading components
  double lambda99_L = 0, lambda99_T = 0;       // c / f99 [m]: 99 % of the energy is longer
  double lambda50_L = 0, lambda50_T = 0;       // c / f50 [m]
  std::vector<SpeedRatio> table;
};

struct WaveResult {
  double c_L = 0, c_T = 0;         // bridge::wave_speeds of the phase along the pulse [m/s]
  double t_ref_L = 0, t_ref_T = 0; // detector on the loading history [s]
  bool has_P = false, has_S = false;
  LoadedFace face;
  std::vector<double> time; // PM sample times [s]
  std::vector<ProbeHistory> probes;
  double pm_fit_L = 0, pm_fit_T = 0, fem_fit_L = 0, fem_fit_T = 0; // fitted speeds [m/s]
  DispersionSummary dispersion;
  std::size_t particles = 0, bonds = 0, fem_dofs = 0, fem_cells = 0;
  std::uint64_t pm_steps = 0;
  unsigned long fem_steps = 0;
  double pm_dt = 0, fem_dt = 0; // [s]
  double pm_wall_s = 0, fem_wall_s = 0;
  ReportRecord record;
};

// Runs both models and evaluates them; writes the files into options.out_dir if given.
// Throws pm::ModelError when the case is not a pulse on a face of a hex2d rectangle.
WaveResult run_wave_validation(const pm::CaseFile& cf, const WaveOptions& options,
                               std::ostream& log);

} // namespace validation
