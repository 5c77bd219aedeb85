#include "run_fragments.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>

#include "pm/errors.hpp"
#include "pm/lattice.hpp"

namespace pm {

RunFragments fragments_of_run(const RunReader& run, std::optional<double> at,
                              const FragmentOptions& options,
                              const std::vector<std::string>& phases) {
  const auto& frames = run.frames();
  if (frames.empty())
    throw OutputError(run.path() + ": the run file holds no frame");
  RunFragments out;
  out.frame = frames.size() - 1;
  if (at) {
    const double tol = 1e-9 * std::max(std::abs(*at), 1e-30);
    if (*at + tol < frames.front().time)
      throw UsageError("--at " + std::to_string(*at) + " s precedes the first frame (t = " +
                       std::to_string(frames.front().time) + " s)");
    for (std::size_t k = 0; k < frames.size(); ++k)
      if (frames[k].time <= *at + tol)
        out.frame = k;
  }
  const FrameRecord fr = run.frame(out.frame);
  const LatticeRecord lat = run.lattice();
  out.time = fr.time;
  out.step = fr.step;

  // The analysed particles and their compact indices.
  std::vector<std::uint8_t> keep_phase(lat.phase_names.size(), phases.empty() ? 1 : 0);
  for (const std::string& name : phases) {
    const auto it = std::find(lat.phase_names.begin(), lat.phase_names.end(), name);
    if (it == lat.phase_names.end())
      throw UsageError("--phase " + name + ": the run has no such phase");
    keep_phase[std::size_t(it - lat.phase_names.begin())] = 1;
  }
  constexpr std::uint32_t none = 0xFFFFFFFFu;
  std::vector<std::uint32_t> compact(lat.particle_count, none);
  for (std::uint32_t i = 0; i < lat.particle_count; ++i)
    if (keep_phase[lat.phase[i]]) {
      compact[i] = std::uint32_t(out.particles.size());
      out.particles.push_back(i);
    }
  const std::size_t n = out.particles.size();
  if (n == 0)
    throw UsageError("no particle of the requested phases in the run");

  FragmentInput in;
  in.dim = lat.dim;
  // Site area (hex) or volume (both BCC kinds): the lattice's own measure.
  in.site_measure = site_measure(lat.dim == 2 ? LatticeKind::Hex2D : LatticeKind::Bcc3D, lat.r0);
  std::array<std::vector<double>, 3> x, v;
  for (int d = 0; d < lat.dim; ++d) {
    x[d].resize(n);
    v[d].resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      x[d][k] = fr.positions[d][out.particles[k]];
      v[d][k] = fr.velocities[d][out.particles[k]];
    }
    in.x[d] = x[d].data();
    in.v[d] = v[d].data();
  }
  in.mass.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    in.mass[k] = lat.particle_mass(out.particles[k]);
  // Intact = initial minus broken by the frame's step (bonds only ever break).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> broken;
  for (const BreakEvent& e : run.break_events())
    if (e.step <= fr.step)
      broken.emplace_back(e.i, e.j);
  std::sort(broken.begin(), broken.end());
  for (const BondRecord& b : lat.bonds)
    if (compact[b.i] != none && compact[b.j] != none &&
        !std::binary_search(broken.begin(), broken.end(), std::make_pair(b.i, b.j)))
      in.bonds.emplace_back(compact[b.i], compact[b.j]);
  out.analysis = analyse_fragments(in, options);
  out.specimen_mass = out.analysis.total_mass;

  // Ecs from the series: kinetic energy at t = 0 plus the boundary work up to the frame.
  const SeriesRecord s = run.series();
  const auto col = [&](const char* name) {
    const auto it = std::find(s.columns.begin(), s.columns.end(), name);
    return it == s.columns.end() ? s.columns.size() : std::size_t(it - s.columns.begin());
  };
  const std::size_t t_col = col("time"), k_col = col("kinetic"), w_col = col("work");
  if (s.rows > 0 && k_col < s.columns.size() && w_col < s.columns.size()) {
    std::size_t row = 0;
    for (std::size_t r = 0; r < s.rows; ++r)
      if (s.at(r, t_col) <= fr.time * (1 + 1e-12))
        row = r;
    out.specific_energy = (s.at(0, k_col) + s.at(row, w_col)) / out.specimen_mass;
  }
  return out;
}

void write_fragments_csv(const RunFragments& f, int dim, std::ostream& out) {
  out << "rank,particles,mass_kg,size_m,x_m,y_m" << (dim == 3 ? ",z_m" : "") << ",vx_m_s,vy_m_s"
      << (dim == 3 ? ",vz_m_s" : "") << ",debris\n";
  out << std::setprecision(10);
  for (std::size_t k = 0; k < f.analysis.fragments.size(); ++k) {
    const Fragment& g = f.analysis.fragments[k];
    out << k << "," << g.particles << "," << g.mass << "," << g.size;
    for (int d = 0; d < dim; ++d)
      out << "," << g.centre[d];
    for (int d = 0; d < dim; ++d)
      out << "," << g.velocity[d];
    out << "," << (g.debris ? 1 : 0) << "\n";
  }
}

void write_passing_csv(const RunFragments& f, std::ostream& out) {
  out << "size_m,passing_mass_fraction\n" << std::setprecision(10);
  for (const auto& [d, p] : f.analysis.passing)
    out << d << "," << p << "\n";
}

void print_fragment_summary(const RunFragments& f, std::ostream& out) {
  const FragmentAnalysis& a = f.analysis;
  out << std::setprecision(4) << "fragments at t = " << f.time << " s (frame " << f.frame
      << ", step " << f.step << "):\n"
      << "  " << a.count << " fragments and " << a.debris_count << " debris pieces ("
      << 100 * a.debris_mass_fraction << " % of the mass) of " << a.fragment_of.size()
      << " particles, specimen mass " << f.specimen_mass << " kg\n"
      << "  largest fragment " << 100 * a.largest_mass_fraction << " % of the mass\n"
      << "  sizes (equivalent diameter): original " << a.original_size << " m, P50 " << a.p50
      << " m, P80 " << a.p80 << " m; t10 = " << a.t10 << " %\n"
      << "  specific input energy Ecs = " << f.specific_energy << " J/kg ("
      << f.specific_energy / 3600 << " kWh/t)\n";
  // Fits are printed only with kFitMinSizes distinct sizes between 5 % and 95 % passing:
  // through a few steps of a coarse lattice they extrapolate (d63 = 0.87 m for the demo's
  // 0.2 m block from 3 points) and say nothing about the distribution.
  std::size_t sizes = 0;
  for (const auto& [d, p] : a.passing)
    if (p > kFitPassingLow && p < kFitPassingHigh)
      ++sizes;
  if (!a.rosin_rammler.points || sizes < kFitMinSizes) {
    out << "  Rosin-Rammler, Gates-Gaudin-Schuhmann: not fitted: only " << sizes << " size"
        << (sizes == 1 ? "" : "s") << " with 5 % < passing < 95 % (a fit needs " << kFitMinSizes
        << ")\n";
    return;
  }
  const auto beyond = [&](double scale) {
    return scale > a.original_size ? " (WARNING: beyond the specimen size; an extrapolation)" : "";
  };
  out << "  Rosin-Rammler: d63 = " << a.rosin_rammler.scale << " m" << beyond(a.rosin_rammler.scale)
      << ", n = " << a.rosin_rammler.exponent << " (r^2 " << a.rosin_rammler.r2 << ", "
      << a.rosin_rammler.points << " points)\n"
      << "  Gates-Gaudin-Schuhmann: dmax = " << a.gates_gaudin_schuhmann.scale << " m"
      << beyond(a.gates_gaudin_schuhmann.scale) << ", m = " << a.gates_gaudin_schuhmann.exponent
      << " (r^2 " << a.gates_gaudin_schuhmann.r2 << ")\n";
}

} // namespace pm
