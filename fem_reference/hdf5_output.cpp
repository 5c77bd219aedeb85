// write_fem_h5(): plain HDF5 C API, one call per dataset or attribute, every id closed.
#include "fem_reference/hdf5_output.hpp"

#include <hdf5.h>

#include <cstdint>

#include "pm/errors.hpp"

namespace fem {
namespace {

class H5File {
public:
  explicit H5File(const std::string& path) : path_(path) {
    id_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (id_ < 0)
      throw pm::OutputError("fem: cannot create " + path);
  }
  ~H5File() { H5Fclose(id_); }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  hid_t group(const std::string& name) {
    const hid_t g = H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    check(g, name);
    groups_.push_back(g);
    return g;
  }
  void close_groups() {
    for (hid_t g : groups_)
      H5Gclose(g);
    groups_.clear();
  }

  void attr(hid_t loc, const char* name, double v) {
    scalar_attr(loc, name, H5T_NATIVE_DOUBLE, &v);
  }
  void attr(hid_t loc, const char* name, std::uint64_t v) {
    scalar_attr(loc, name, H5T_NATIVE_UINT64, &v);
  }
  void attr(hid_t loc, const char* name, const std::string& v) {
    const hid_t type = string_type();
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    const char* p = v.c_str();
    const herr_t e = a < 0 ? -1 : H5Awrite(a, type, &p);
    if (a >= 0)
      H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
    check(e, name);
  }
  // A dataset of doubles with the given shape (row-major).
  void data(hid_t loc, const char* name, const std::vector<hsize_t>& shape,
            const std::vector<double>& values) {
    const hid_t space = H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
    const hid_t d =
        H5Dcreate2(loc, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t e = d < 0 ? -1
                           : (values.empty() ? 0
                                             : H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                                        H5P_DEFAULT, values.data()));
    if (d >= 0)
      H5Dclose(d);
    H5Sclose(space);
    check(e, name);
  }
  void strings(hid_t loc, const char* name, const std::vector<std::string>& v) {
    std::vector<const char*> p;
    for (const auto& s : v)
      p.push_back(s.c_str());
    const hsize_t n = v.size();
    const hid_t type = string_type();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t d = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t e =
        d < 0 ? -1 : (p.empty() ? 0 : H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()));
    if (d >= 0)
      H5Dclose(d);
    H5Sclose(space);
    H5Tclose(type);
    check(e, name);
  }

private:
  static hid_t string_type() {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
  }
  void scalar_attr(hid_t loc, const char* name, hid_t type, const void* v) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t e = a < 0 ? -1 : H5Awrite(a, type, v);
    if (a >= 0)
      H5Aclose(a);
    H5Sclose(space);
    check(e, name);
  }
  void check(hid_t e, const std::string& what) const {
    if (e < 0)
      throw pm::OutputError("fem: writing " + what + " to " + path_ + " failed");
  }
  std::string path_;
  hid_t id_ = -1;
  std::vector<hid_t> groups_;
};

template <std::size_t N> std::vector<double> flat(const std::vector<std::array<double, N>>& v) {
  std::vector<double> out;
  for (const auto& a : v)
    out.insert(out.end(), a.begin(), a.end());
  return out;
}

} // namespace

void write_fem_h5(const std::string& path, const FemRecord& r) {
  H5File f(path);
  const hid_t meta = f.group("/meta");
  f.attr(meta, "mode", r.mode);
  f.attr(meta, "case", r.case_path);
  f.attr(meta, "format", std::string("pmfrag-fem 1"));
  f.strings(meta, "case_toml", {r.case_toml});

  const hid_t mesh = f.group("/mesh");
  f.attr(mesh, "dim", std::uint64_t(r.mesh.dim));
  f.attr(mesh, "degree", std::uint64_t(r.mesh.degree));
  f.attr(mesh, "cells", std::uint64_t(r.mesh.cells));
  f.attr(mesh, "vertices", std::uint64_t(r.mesh.vertices));
  f.attr(mesh, "dofs", std::uint64_t(r.mesh.dofs));
  f.attr(mesh, "constrained_dofs", std::uint64_t(r.mesh.constrained_dofs));
  f.attr(mesh, "h_min", r.mesh.h_min);
  f.attr(mesh, "h_max", r.mesh.h_max);

  const hid_t mat = f.group("/materials");
  f.strings(mat, "names", r.material_names);
  f.strings(mat, "notes", r.material_notes);

  const hid_t solver = f.group("/solver");
  if (r.solve) {
    f.attr(solver, "solver", r.solve->solver);
    f.attr(solver, "iterations", std::uint64_t(r.solve->iterations));
    f.attr(solver, "residual", r.solve->residual);
    f.attr(solver, "setup_s", r.solve->setup_s);
    f.attr(solver, "assembly_s", r.solve->assembly_s);
    f.attr(solver, "preconditioner_s", r.solve->preconditioner_s);
    f.attr(solver, "solve_s", r.solve->solve_s);
  }
  if (r.dynamic) {
    const auto& d = *r.dynamic;
    f.attr(solver, "dt", d.dt);
    f.attr(solver, "dt_bound", d.dt_bound);
    f.attr(solver, "omega_max", d.omega_max);
    f.attr(solver, "steps", std::uint64_t(d.steps));
    f.attr(solver, "wall_s", d.wall_s);
    f.attr(solver, "dof_updates_per_s", d.dof_updates_per_s);
  }

  const hid_t pts = f.group("/points");
  const hsize_t np = r.points.size();
  f.strings(pts, "names", r.point_names);
  f.data(pts, "position", {np, 3}, flat(r.points));
  f.data(pts, "displacement", {np, 3}, flat(r.point_displacement));
  f.data(pts, "stress", {np, 6}, flat(r.point_stress));

  const hid_t reac = f.group("/reactions");
  std::vector<std::string> names;
  std::vector<Vector> forces;
  for (const auto& x : r.reactions) {
    names.push_back(x.group);
    forces.push_back(x.force);
  }
  f.strings(reac, "groups", names);
  f.data(reac, "force", {hsize_t(forces.size()), 3}, flat(forces));

  if (r.dynamic) {
    const auto& d = *r.dynamic;
    const hid_t s = f.group("/series");
    const hsize_t n = d.time.size();
    f.data(s, "time", {n}, d.time);
    f.data(s, "kinetic", {n}, d.kinetic);
    f.data(s, "strain", {n}, d.strain);
    f.data(s, "work", {n}, d.work);
    const hsize_t ng = d.reactions.empty() ? 0 : d.reactions[0].size();
    std::vector<double> rv, pu, pv, ps;
    for (const auto& row : d.reactions)
      for (const auto& v : row)
        rv.insert(rv.end(), v.begin(), v.end());
    const hsize_t nprobe = d.probes.empty() ? 0 : d.probes[0].size();
    for (const auto& row : d.probes)
      for (const auto& p : row) {
        pu.insert(pu.end(), p.u.begin(), p.u.end());
        pv.insert(pv.end(), p.v.begin(), p.v.end());
        ps.insert(ps.end(), p.stress.begin(), p.stress.end());
      }
    f.data(s, "reactions", {n, ng, 3}, rv);
    f.data(s, "probe_u", {n, nprobe, 3}, pu);
    f.data(s, "probe_v", {n, nprobe, 3}, pv);
    f.data(s, "probe_stress", {n, nprobe, 6}, ps);
  }
  f.close_groups();
}

} // namespace fem
