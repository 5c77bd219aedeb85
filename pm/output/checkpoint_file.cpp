#include "checkpoint_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hdf5_support.hpp"
#include "pm/errors.hpp"
#include "pm/regular_file.hpp"

namespace pm {
namespace {

using h5::Handle;

template <class T> struct H5Type;
template <> struct H5Type<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <> struct H5Type<std::uint32_t> {
  static hid_t file() { return H5T_STD_U32LE; }
  static hid_t memory() { return H5T_NATIVE_UINT32; }
};
template <> struct H5Type<std::uint8_t> {
  static hid_t file() { return H5T_STD_U8LE; }
  static hid_t memory() { return H5T_NATIVE_UINT8; }
};

template <class T>
void put(hid_t group, const std::string& name, const std::vector<T>& v, const std::string& f) {
  h5::write_dataset(group, name, H5Type<T>::file(), H5Type<T>::memory(), {hsize_t(v.size())},
                    v.data(), f);
}

template <class T> std::vector<T> get(hid_t group, const std::string& name, const std::string& f) {
  std::vector<hsize_t> dims;
  return h5::read_numeric<T>(group, name, 1, dims, f);
}

void put_u64(hid_t object, const std::string& name, std::uint64_t v, const std::string& f) {
  h5::write_scalar_attribute(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &v, f);
}
void put_f64(hid_t object, const std::string& name, double v, const std::string& f) {
  h5::write_scalar_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, f);
}

const char* kXyz[3] = {"x", "y", "z"};

void write_all(const std::string& tmp, const std::string& path, const CheckpointData& c) {
  h5::QuietErrors quiet;
  // The 1.8 format: superblock v2 and object headers v2, every metadata block checksummed, so
  // a damaged checkpoint is refused by HDF5's checks instead of parsed (fuzzing a default
  // v0 file reached a use-after-free inside HDF5 1.10's header parsing; doc/robustness.md).
  Handle fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), path, "cannot create a property list"),
              H5Pclose);
  h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), path,
            "cannot set the checkpoint's format bounds");
  Handle file(h5::check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), path,
                           "cannot create the checkpoint"),
              H5Fclose);
  {
    Handle meta = h5::create_group(file.get(), "meta", path);
    h5::write_string_attribute(meta.get(), "format", kCheckpointFormat, path);
    put_u64(meta.get(), "format_version", kCheckpointVersion, path);
    h5::write_string(meta.get(), "case_toml", c.case_toml, path);
    h5::write_string(meta.get(), "case_path", c.case_path, path);
    h5::write_string(meta.get(), "build_info", c.build_info, path);
    h5::write_string(meta.get(), "run_file", c.run_file, path);
    put_u64(meta.get(), "next_frame", c.next_frame, path);
    put_u64(meta.get(), "next_series_row", c.next_series_row, path);
  }
  const State& s = c.simulation.state;
  const Particles& p = s.particles;
  {
    Handle g = h5::create_group(file.get(), "state", path);
    put_u64(g.get(), "dim", std::uint64_t(p.dim), path);
    put_u64(g.get(), "particle_count", p.size(), path);
    put_u64(g.get(), "stride", std::uint64_t(s.slots.stride), path);
    put_f64(g.get(), "time", s.time, path);
    put_u64(g.get(), "step", s.step, path);
    put_f64(g.get(), "broken_energy", s.broken_energy, path);
    put_f64(g.get(), "boundary_work", s.boundary_work, path);
    put_f64(g.get(), "damped_energy", s.damped_energy, path); // 0 without [damping]
    put_u64(g.get(), "broken_bonds", s.broken_bonds, path);
    for (int d = 0; d < p.dim; ++d) {
      put(g.get(), std::string("position_") + kXyz[d], p.x[d], path);
      put(g.get(), std::string("velocity_") + kXyz[d], p.v[d], path);
      put(g.get(), std::string("force_") + kXyz[d], p.f[d], path);
    }
    put(g.get(), "phase", p.phase, path);
    put(g.get(), "motion", p.motion, path);
    put(g.get(), "slot_neighbour", s.slots.neighbour, path);
    put(g.get(), "slot_bond_class", s.slots.bond_class, path);
    put(g.get(), "initial_bond_count", s.slots.initial_count, path);
    put(g.get(), "slot_break2", s.slots.break2, path);         // empty without strength disorder
    put(g.get(), "slot_rest_scale", s.slots.rest_scale, path); // empty without site jitter
    put(g.get(), "slot_stiffness_scale", s.slots.stiffness_scale, path); // empty: every w = 1
    // Model::mass_scale (empty: class masses). Part of the model, but stored so that a model
    // whose masses were set after building restarts with them (Simulation::restore).
    put(g.get(), "mass_scale", c.simulation.mass_scale, path);
  }
  {
    Handle g = h5::create_group(file.get(), "simulation", path);
    put_f64(g.get(), "initial_energy", c.simulation.initial_energy, path);
    put(g.get(), "constrained_force_before", c.simulation.constrained_force_before, path);
    put(g.get(), "over_break", c.simulation.over_break, path);
    put(g.get(), "damping_force", c.simulation.damping_force, path); // empty without [damping]
  }
  {
    const ContactsState& k = c.simulation.contacts;
    Handle g = h5::create_group(file.get(), "contacts", path);
    put(g.get(), "candidate_start", k.list.candidate_start, path);
    put(g.get(), "candidate", k.list.candidate, path);
    put(g.get(), "pair_i", k.list.pair_i, path);
    put(g.get(), "pair_j", k.list.pair_j, path);
    put(g.get(), "pair_slot", k.list.pair_slot, path);
    for (int d = 0; d < 3; ++d)
      put(g.get(), std::string("reference_") + kXyz[d], k.list.reference[d], path);
    put(g.get(), "cell_origin", k.list.cell_origin, path); // 3 values; empty: contacts off
    put_u64(g.get(), "active", k.active, path);
    put_u64(g.get(), "rebuilds", k.list.rebuilds, path);
    put_u64(g.get(), "full_rebuilds", k.list.full_rebuilds, path);
    put_u64(g.get(), "movers", k.list.movers, path);
  }
  {
    // Contact friction: the dissipated energy and each listed pair's shear history xi
    // (aligned with /contacts/pair_i; empty datasets without friction).
    const ContactsState& k = c.simulation.contacts;
    Handle g = h5::create_group(file.get(), "friction", path);
    put_f64(g.get(), "dissipated", s.friction_energy, path);
    for (int d = 0; d < 3; ++d)
      put(g.get(), std::string("shear_") + kXyz[d], k.shear[d], path);
  }
  h5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), path, "cannot flush the checkpoint");
  h5::check(file.close(), path, "cannot close the checkpoint");
}

} // namespace

void write_checkpoint(const std::string& path, const CheckpointData& data) {
  const std::string tmp = path + ".tmp";
  std::remove(tmp.c_str()); // a symlink planted there is removed, not written through
  try {
    write_all(tmp, path, data);
  } catch (const std::runtime_error& e) {
    std::remove(tmp.c_str());
    throw OutputError(e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot rename the new checkpoint into place: " + ec.message());
  }
}

CheckpointData read_checkpoint(const std::string& path) {
  CheckpointData c;
  try {
    h5::QuietErrors quiet;
    require_regular_file(path, "a checkpoint");
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw std::runtime_error(path + ": not an HDF5 file (a pmfrag checkpoint was expected)");
    Handle file(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path,
                             "cannot open the checkpoint"),
                H5Fclose);
    if (!h5::link_exists(file.get(), "meta"))
      throw std::runtime_error(path + ": not a pmfrag checkpoint (no /meta)");
    Handle meta = h5::open_group(file.get(), "meta", path);
    const std::string format = h5::read_string_attribute(meta.get(), "format", path, "/meta");
    if (format != kCheckpointFormat)
      throw std::runtime_error(path + ": format '" + format + "', not a pmfrag checkpoint");
    const std::uint64_t version =
        h5::read_uint64_attribute(meta.get(), "format_version", path, "/meta");
    if (version != std::uint64_t(kCheckpointVersion))
      throw std::runtime_error(path + ": checkpoint format version " + std::to_string(version) +
                               "; this pmfrag reads version " + std::to_string(kCheckpointVersion) +
                               " only");
    c.case_toml = h5::read_string(meta.get(), "case_toml", path);
    c.case_path = h5::read_string(meta.get(), "case_path", path);
    c.build_info = h5::read_string(meta.get(), "build_info", path);
    c.run_file = h5::read_string(meta.get(), "run_file", path);
    c.next_frame = h5::read_uint64_attribute(meta.get(), "next_frame", path, "/meta");
    c.next_series_row = h5::read_uint64_attribute(meta.get(), "next_series_row", path, "/meta");

    State& s = c.simulation.state;
    Particles& p = s.particles;
    Handle g = h5::open_group(file.get(), "state", path);
    const auto u64 = [&](const char* name) {
      return h5::read_uint64_attribute(g.get(), name, path, "/state");
    };
    const std::uint64_t dim = u64("dim"), n = u64("particle_count"), stride = u64("stride");
    if (!(dim == 2 || dim == 3) || stride == 0 || stride > 64)
      throw std::runtime_error(path + ": /state: dim " + std::to_string(dim) + ", stride " +
                               std::to_string(stride) + " out of range");
    s.time = h5::read_double_attribute(g.get(), "time", path, "/state");
    s.step = u64("step");
    s.broken_energy = h5::read_double_attribute(g.get(), "broken_energy", path, "/state");
    s.boundary_work = h5::read_double_attribute(g.get(), "boundary_work", path, "/state");
    // Local damping's accumulator and forces: absent in checkpoints written before [damping]
    // existed (same format version: an older file simply has no damping, and an older pmfrag
    // rejects a case with [damping] as an unknown table before it reads a checkpoint).
    if (H5Aexists(g.get(), "damped_energy") > 0)
      s.damped_energy = h5::read_double_attribute(g.get(), "damped_energy", path, "/state");
    s.broken_bonds = u64("broken_bonds");
    p.dim = int(dim);
    const auto expect = [&](std::size_t got, std::size_t want, const std::string& what) {
      if (got != want)
        throw std::runtime_error(path + ": " + what + " holds " + std::to_string(got) +
                                 " values, expected " + std::to_string(want));
    };
    for (int d = 0; d < p.dim; ++d) {
      p.x[d] = get<double>(g.get(), std::string("position_") + kXyz[d], path);
      p.v[d] = get<double>(g.get(), std::string("velocity_") + kXyz[d], path);
      p.f[d] = get<double>(g.get(), std::string("force_") + kXyz[d], path);
      expect(p.x[d].size(), n, "/state/position");
      expect(p.v[d].size(), n, "/state/velocity");
      expect(p.f[d].size(), n, "/state/force");
    }
    p.phase = get<std::uint8_t>(g.get(), "phase", path);
    p.motion = get<std::uint8_t>(g.get(), "motion", path);
    expect(p.phase.size(), n, "/state/phase");
    expect(p.motion.size(), n, "/state/motion");
    s.slots.stride = int(stride);
    s.slots.neighbour = get<std::uint32_t>(g.get(), "slot_neighbour", path);
    s.slots.bond_class = get<std::uint8_t>(g.get(), "slot_bond_class", path);
    s.slots.initial_count = get<std::uint8_t>(g.get(), "initial_bond_count", path);
    expect(s.slots.neighbour.size(), s.slots.storage_size(n), "/state/slot_neighbour");
    expect(s.slots.bond_class.size(), s.slots.storage_size(n), "/state/slot_bond_class");
    expect(s.slots.initial_count.size(), n, "/state/initial_bond_count");
    s.slots.break2 = get<double>(g.get(), "slot_break2", path);
    if (!s.slots.break2.empty())
      expect(s.slots.break2.size(), s.slots.storage_size(n), "/state/slot_break2");
    if (h5::link_exists(g.get(), "slot_rest_scale")) { // absent in files before site jitter
      s.slots.rest_scale = get<double>(g.get(), "slot_rest_scale", path);
      if (!s.slots.rest_scale.empty())
        expect(s.slots.rest_scale.size(), s.slots.storage_size(n), "/state/slot_rest_scale");
    }
    // Per-bond stiffness weights and per-particle masses: absent in files before random
    // networks (every w = 1, class masses).
    if (h5::link_exists(g.get(), "slot_stiffness_scale")) {
      s.slots.stiffness_scale = get<double>(g.get(), "slot_stiffness_scale", path);
      if (!s.slots.stiffness_scale.empty())
        expect(s.slots.stiffness_scale.size(), s.slots.storage_size(n),
               "/state/slot_stiffness_scale");
    }
    if (h5::link_exists(g.get(), "mass_scale")) {
      c.simulation.mass_scale = get<double>(g.get(), "mass_scale", path);
      if (!c.simulation.mass_scale.empty())
        expect(c.simulation.mass_scale.size(), n, "/state/mass_scale");
    }
    for (std::uint32_t j : s.slots.neighbour)
      if (j >= n)
        throw std::runtime_error(path + ": /state/slot_neighbour names particle " +
                                 std::to_string(j) + " of " + std::to_string(n));

    Handle sim = h5::open_group(file.get(), "simulation", path);
    c.simulation.initial_energy =
        h5::read_double_attribute(sim.get(), "initial_energy", path, "/simulation");
    c.simulation.constrained_force_before =
        get<double>(sim.get(), "constrained_force_before", path);
    c.simulation.over_break = get<std::uint8_t>(sim.get(), "over_break", path);
    if (h5::link_exists(sim.get(), "damping_force")) {
      c.simulation.damping_force = get<double>(sim.get(), "damping_force", path);
      if (!c.simulation.damping_force.empty())
        expect(c.simulation.damping_force.size(), dim * n, "/simulation/damping_force");
    }

    Handle k = h5::open_group(file.get(), "contacts", path);
    ContactsState& cs = c.simulation.contacts;
    cs.list.candidate_start = get<std::uint32_t>(k.get(), "candidate_start", path);
    cs.list.candidate = get<std::uint32_t>(k.get(), "candidate", path);
    cs.list.pair_i = get<std::uint32_t>(k.get(), "pair_i", path);
    cs.list.pair_j = get<std::uint32_t>(k.get(), "pair_j", path);
    cs.list.pair_slot = get<std::uint32_t>(k.get(), "pair_slot", path);
    for (int d = 0; d < 3; ++d)
      cs.list.reference[d] = get<double>(k.get(), std::string("reference_") + kXyz[d], path);
    cs.active = h5::read_uint64_attribute(k.get(), "active", path, "/contacts");
    cs.list.rebuilds = h5::read_uint64_attribute(k.get(), "rebuilds", path, "/contacts");
    // The reference cell list's origin and the partial-update counters: absent in checkpoints
    // written before the partial updates (the list then rebuilds in full at its next update).
    if (h5::link_exists(k.get(), "cell_origin")) {
      cs.list.cell_origin = get<double>(k.get(), "cell_origin", path);
      if (!cs.list.cell_origin.empty())
        expect(cs.list.cell_origin.size(), 3, "/contacts/cell_origin");
      for (double o : cs.list.cell_origin)
        if (!std::isfinite(o))
          throw std::runtime_error(path + ": /contacts/cell_origin is not finite");
    }
    if (H5Aexists(k.get(), "full_rebuilds") > 0)
      cs.list.full_rebuilds =
          h5::read_uint64_attribute(k.get(), "full_rebuilds", path, "/contacts");
    if (H5Aexists(k.get(), "movers") > 0)
      cs.list.movers = h5::read_uint64_attribute(k.get(), "movers", path, "/contacts");
    // References: one per particle for each axis of the run, or none (contacts off).
    for (int d = 0; d < 3; ++d)
      if (!cs.list.reference[d].empty())
        expect(cs.list.reference[d].size(), d < p.dim ? n : 0,
               std::string("/contacts/reference_") + kXyz[d]);
    if (!cs.list.cell_origin.empty() && cs.list.reference[0].empty())
      throw std::runtime_error(path + ": /contacts/cell_origin without reference positions");
    if (cs.list.pair_j.size() != cs.list.pair_i.size() ||
        cs.list.pair_slot.size() != cs.list.pair_i.size())
      throw std::runtime_error(path + ": /contacts pair lists differ in length");
    if (!cs.list.candidate_start.empty() && cs.list.candidate_start.size() != n + 1)
      throw std::runtime_error(path + ": /contacts/candidate_start has the wrong length");
    for (std::size_t q = 0; q < cs.list.pair_i.size(); ++q)
      if (cs.list.pair_i[q] >= n || cs.list.pair_j[q] >= n)
        throw std::runtime_error(path + ": /contacts pair names a particle out of range");
    for (std::uint32_t q : cs.list.candidate_start)
      if (q > cs.list.candidate.size())
        throw std::runtime_error(path + ": /contacts/candidate_start out of range");
    for (std::uint32_t q : cs.list.candidate)
      if (q >= n)
        throw std::runtime_error(path + ": /contacts/candidate names a particle out of range");
    // /friction: absent in checkpoints written before contact friction (no history, nothing
    // dissipated; a case with friction then refuses the checkpoint in Simulation::restore).
    if (h5::link_exists(file.get(), "friction")) {
      Handle fr = h5::open_group(file.get(), "friction", path);
      s.friction_energy = h5::read_double_attribute(fr.get(), "dissipated", path, "/friction");
      for (int d = 0; d < 3; ++d) {
        cs.shear[d] = get<double>(fr.get(), std::string("shear_") + kXyz[d], path);
        if (!cs.shear[d].empty())
          expect(cs.shear[d].size(), cs.list.pair_i.size(),
                 std::string("/friction/shear_") + kXyz[d]);
      }
    }
  } catch (const Error&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
  return c;
}

} // namespace pm
