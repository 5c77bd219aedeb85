// Run files (pm::RunReader): metadata, the lattice, frames as numpy arrays, the series as a
// dict of columns, break events. Malformed or missing files raise pmfrag.OutputError with the
// reader's message.
#include <memory>
#include <optional>
#include <stdexcept>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "pm/errors.hpp"
#include "pm/output/run_reader.hpp"
#include "pm/run/run_fragments.hpp"

namespace pmpy {
namespace {

// The reader reports a bad file as std::runtime_error; to Python that is an OutputError.
template <class F> auto reading(F&& f) {
  try {
    return f();
  } catch (const pm::Error&) {
    throw;
  } catch (const std::out_of_range&) {
    throw; // IndexError
  } catch (const std::runtime_error& e) {
    throw pm::OutputError(e.what());
  }
}

struct RunFile {
  std::unique_ptr<pm::RunReader> reader_;
  std::string path_;
  // The open reader; after close() every use is an OutputError.
  const pm::RunReader& get() const {
    if (!reader_)
      throw pm::OutputError(path_ + ": the run file was closed");
    return *reader_;
  }
};

py::dict frame_to_dict(const pm::RunReader& r, std::size_t k) {
  const pm::FrameRecord f = r.frame(k);
  const std::size_t n = r.particle_count();
  py::dict d;
  d["time"] = f.time;
  d["step"] = f.step;
  d["positions"] = soa_to_array(f.positions, r.dim(), n);
  d["velocities"] = soa_to_array(f.velocities, r.dim(), n);
  d["forces"] = soa_to_array(f.forces, r.dim(), n);
  d["damage"] = vector_to_array(f.damage);
  if (!f.fragment.empty()) // format 3 on: the fragment rank of each particle
    d["fragment"] = vector_to_array(f.fragment);
  return d;
}

py::dict lattice_to_dict(const pm::LatticeRecord& l) {
  py::dict d;
  d["dim"] = l.dim;
  d["particle_count"] = l.particle_count;
  d["r0"] = l.r0;
  d["thickness"] = l.thickness;
  d["dt"] = l.dt;
  d["time"] = l.time;
  d["step"] = l.step;
  d["positions"] = soa_to_array(l.positions, l.dim, l.particle_count);
  d["phase"] = vector_to_array(l.phase);
  d["phase_names"] = l.phase_names;
  d["motion_class"] = vector_to_array(l.motion_class);
  d["initial_bond_count"] = vector_to_array(l.initial_bond_count);
  d["motion_class_mass"] = vector_to_array(l.motion_class_mass);
  // Per-particle masses [kg]: motion_class_mass[motion_class] times /lattice/mass_scale.
  std::vector<double> mass(l.particle_count);
  for (std::size_t i = 0; i < l.particle_count; ++i)
    mass[i] = l.particle_mass(i);
  d["particle_mass"] = vector_to_array(mass);
  py::array_t<std::uint32_t> bonds({static_cast<py::ssize_t>(l.bonds.size()), py::ssize_t(3)});
  for (std::size_t b = 0; b < l.bonds.size(); ++b) {
    bonds.mutable_data()[3 * b] = l.bonds[b].i;
    bonds.mutable_data()[3 * b + 1] = l.bonds[b].j;
    bonds.mutable_data()[3 * b + 2] = l.bonds[b].bond_class;
  }
  d["bonds"] = bonds;
  py::list classes;
  for (const pm::BondClass& c : l.bond_classes) {
    py::dict e;
    e["type_name"] = c.type_name;
    e["shell"] = c.shell;
    e["p"] = c.law.p;
    e["q"] = c.law.q;
    e["G"] = c.law.G;
    e["H"] = c.law.H;
    e["rest_length"] = c.rest_length;
    e["break_length"] = c.break_length;
    classes.append(e);
  }
  d["bond_classes"] = classes;
  py::dict groups;
  for (const pm::Group& g : l.groups)
    groups[py::str(g.name)] = vector_to_array(g.particles);
  d["groups"] = groups;
  return d;
}

py::dict series_to_dict(const pm::SeriesRecord& s) {
  py::dict d;
  for (std::size_t c = 0; c < s.columns.size(); ++c) {
    py::array_t<double> col(static_cast<py::ssize_t>(s.rows));
    for (std::size_t r = 0; r < s.rows; ++r)
      col.mutable_data()[r] = s.at(r, c);
    d[py::str(s.columns[c])] = col;
  }
  return d;
}

// The fragment analysis of a frame (pm::fragments_of_run) as plain Python values and arrays.
py::dict fragments_to_dict(const pm::RunFragments& f) {
  const pm::FragmentAnalysis& a = f.analysis;
  py::dict d;
  d["frame"] = f.frame;
  d["time"] = f.time;
  d["step"] = f.step;
  d["specimen_mass"] = f.specimen_mass;
  d["specific_energy"] = f.specific_energy;
  d["count"] = a.count;
  d["debris_count"] = a.debris_count;
  d["debris_mass_fraction"] = a.debris_mass_fraction;
  d["largest_mass_fraction"] = a.largest_mass_fraction;
  d["original_size"] = a.original_size;
  d["p50"] = a.p50;
  d["p80"] = a.p80;
  d["t10"] = a.t10;
  d["rosin_rammler"] = py::dict(
      py::arg("scale") = a.rosin_rammler.scale, py::arg("exponent") = a.rosin_rammler.exponent,
      py::arg("r2") = a.rosin_rammler.r2, py::arg("points") = a.rosin_rammler.points);
  d["gates_gaudin_schuhmann"] = py::dict(py::arg("scale") = a.gates_gaudin_schuhmann.scale,
                                         py::arg("exponent") = a.gates_gaudin_schuhmann.exponent,
                                         py::arg("r2") = a.gates_gaudin_schuhmann.r2,
                                         py::arg("points") = a.gates_gaudin_schuhmann.points);
  std::vector<double> size, mass;
  std::vector<std::size_t> count;
  for (const pm::Fragment& fr : a.fragments) {
    size.push_back(fr.size);
    mass.push_back(fr.mass);
    count.push_back(fr.particles);
  }
  d["sizes"] = vector_to_array(size);
  d["masses"] = vector_to_array(mass);
  d["particles"] = py::cast(count);
  // Run-file particle index -> fragment rank (-1: not analysed, e.g. another phase).
  std::vector<long long> of(f.particles.empty() ? 0 : f.particles.back() + 1, -1);
  for (std::size_t i = 0; i < f.particles.size(); ++i)
    of[f.particles[i]] = a.fragment_of[i];
  d["fragment_of"] = py::cast(of);
  return d;
}

} // namespace

void bind_run_file(py::module_& m) {
  py::class_<RunFile>(m, "RunFile", "A run file opened read-only (pm::RunReader).")
      .def_property_readonly("path", [](const RunFile& f) { return f.get().path(); })
      .def_property_readonly("dim", [](const RunFile& f) { return f.get().dim(); })
      .def_property_readonly("particle_count",
                             [](const RunFile& f) { return f.get().particle_count(); })
      .def(
          "meta",
          [](const RunFile& f) {
            const pm::RunMetaStrings s = reading([&] { return f.get().meta(); });
            py::dict d;
            d["case_toml"] = s.case_toml;
            d["case_path"] = s.case_path;
            d["build_info"] = s.build_info;
            d["pmfrag_version"] = s.pmfrag_version;
            d["created"] = s.created;
            return d;
          },
          "Provenance: case_toml (the resolved case), case_path, build_info, pmfrag_version, "
          "created.")
      .def(
          "lattice",
          [](const RunFile& f) {
            return lattice_to_dict(reading([&] { return f.get().lattice(); }));
          },
          "The model at creation: positions (n, dim), bonds (b, 3), phase, groups, ...")
      .def_property_readonly("frames",
                             [](const RunFile& f) {
                               py::list l;
                               for (const pm::FrameInfo& i : f.get().frames()) {
                                 py::dict d;
                                 d["name"] = i.name;
                                 d["time"] = i.time;
                                 d["step"] = i.step;
                                 l.append(d);
                               }
                               return l;
                             })
      .def("__len__", [](const RunFile& f) { return f.get().frames().size(); })
      .def(
          "frame",
          [](const RunFile& f, long long k) {
            const long long n = static_cast<long long>(f.get().frames().size());
            const long long j = k < 0 ? k + n : k;
            if (j < 0)
              throw std::out_of_range(f.get().path() + ": frame " + std::to_string(k) +
                                      " requested, the file has " + std::to_string(n));
            return reading([&] { return frame_to_dict(f.get(), std::size_t(j)); });
          },
          py::arg("k"),
          "Frame k (negative counts from the end): time, step, positions, velocities, forces "
          "(n, dim), damage (n,); new arrays.")
      .def(
          "series",
          [](const RunFile& f) {
            return series_to_dict(reading([&] { return f.get().series(); }));
          },
          "The time series as {column: float64 array}, in the file's column order.")
      .def(
          "breaks",
          [](const RunFile& f) {
            return break_events_to_dict(reading([&] { return f.get().break_events(); }));
          },
          "Break events as numpy columns: time, step, i, j, slot, class, midpoint (k, 3), "
          "stretch, energy.")
      .def(
          "fragments",
          [](const RunFile& f, std::optional<double> at, const std::string& rule,
             std::size_t debris_below, const std::vector<std::string>& phases) {
            pm::FragmentOptions o;
            if (rule == "two-edge")
              o.rule = pm::FragmentRule::TwoEdgeConnected;
            else if (rule == "connected")
              o.rule = pm::FragmentRule::Connected;
            else
              throw pm::UsageError("fragments: rule must be \"two-edge\" or \"connected\", not \"" +
                                   rule + "\"");
            o.debris_below = debris_below;
            return fragments_to_dict(
                reading([&] { return pm::fragments_of_run(f.get(), at, o, phases); }));
          },
          py::arg("at") = py::none(), py::arg("rule") = "two-edge", py::arg("debris_below") = 2,
          py::arg("phases") = std::vector<std::string>{},
          "Fragments at the last frame at or before `at` (default: the last frame), as "
          "`pmfrag fragments` computes them (doc/fragments.md): count, largest_mass_fraction, "
          "p50, p80, t10, specific_energy [J/kg], fits, sizes/masses per fragment, "
          "fragment_of per particle.")
      .def(
          "close", [](RunFile& f) { f.reader_.reset(); },
          "Closes the file (HDF5 cannot replace a file that is open; a run with overwrite=True "
          "of the same name needs it closed).")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](RunFile& f, py::args) { f.reader_.reset(); })
      .def("__repr__", [](const RunFile& f) {
        return "<pmfrag.RunFile " + f.path_ + (f.reader_ ? "" : " (closed)") + ">";
      });

  m.def(
      "open_run",
      [](py::object path) {
        const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
        return RunFile{reading([&] { return std::make_unique<pm::RunReader>(p); }), p};
      },
      py::arg("path"), "Opens a run file (NAME.h5) written by a run.");
}

} // namespace pmpy
