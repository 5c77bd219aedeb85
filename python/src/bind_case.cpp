// Cases (from a file, text or a dict, with overrides) and plans: the model's counts and dt,
// stepping with callbacks, the state as numpy arrays, probes, energies, break events, runs to
// the end that write the run file like `pmfrag run`, and plans resumed from a checkpoint.
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "open/open_case.hpp"
#include "pm/case/toml_reader.hpp"
#include "pm/errors.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/runner.hpp"
#include "pm/run/scheduled_output.hpp"
#include "pm/run/threads.hpp"

namespace pmpy {
namespace {

// The plan and its simulation; the Python object is the handle callbacks receive.
struct Plan {
  pm::RunPlan plan;
  std::optional<pm::ResumePoint> resumed; // where run() continues a resumed plan's output
  pm::Simulation& sim() { return *plan.simulation; }
  const pm::Particles& particles() const { return plan.simulation->state().particles; }
};

Case finish(toml::table table, py::handle overrides, const std::string& path) {
  apply_overrides(table, overrides);
  Case c;
  c.table = table;
  c.file = pm::open_case_table(std::move(table), path); // what `pmfrag run` and `check` do
  return c;
}

Plan resume(py::handle checkpoint) {
  const std::string path = py::str(py::module_::import("os").attr("fspath")(checkpoint));
  pm::ResumedPlan r = pm::resume_plan(path);
  return Plan{std::move(r.plan), std::move(r.at)};
}

Case load_file(const std::string& path, py::handle overrides) {
  return finish(pm::parse_toml_file(path), overrides, path);
}

Case load_text(const std::string& text, const std::string& path, py::handle overrides) {
  return finish(pm::parse_toml_text(text, path), overrides, path);
}

Case load_dict(py::handle dict, const std::string& path, py::handle overrides) {
  toml::table t;
  try {
    t = dict_to_table(dict, "");
  } catch (const pm::CaseError& e) {
    throw pm::CaseError(path + ": " + e.what());
  }
  return finish(std::move(t), overrides, path);
}

Case load_any(py::handle source, py::handle overrides, py::handle path) {
  if (PyDict_Check(source.ptr()))
    return load_dict(source, path.is_none() ? "<dict>" : py::str(path).cast<std::string>(),
                     overrides);
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const std::string p = py::str(py::module_::import("os").attr("fspath")(source));
    return load_file(p, overrides);
  }
  throw pm::UsageError("load_case expects a file path or a dict, got " +
                       py::str(py::type::handle_of(source).attr("__name__")).cast<std::string>());
}

template <class K> py::dict pairs_to_dict(const std::vector<std::pair<std::string, K>>& v) {
  py::dict d;
  for (const auto& [k, n] : v)
    d[py::str(k)] = n;
  return d;
}

py::dict counts_to_dict(const pm::ModelCounts& c) {
  py::dict d;
  d["particles"] = c.particles;
  d["bonds"] = c.bonds;
  d["particles_per_phase"] = pairs_to_dict(c.particles_per_phase);
  d["bonds_per_type"] = pairs_to_dict(c.bonds_per_type);
  d["particles_per_group"] = pairs_to_dict(c.particles_per_group);
  return d;
}

py::dict energy_to_dict(const pm::EnergyLedger& e) {
  py::dict d;
  d["kinetic"] = e.kinetic;
  d["bond"] = e.bond;
  d["contact"] = e.contact;
  d["broken"] = e.broken;
  d["work"] = e.work;
  d["damped"] = e.damped;
  d["friction"] = e.friction;
  d["initial"] = e.initial;
  d["residual"] = e.residual();
  d["scale"] = pm::energy_scale(e);
  return d;
}

// n steps without the GIL; the health check of the runner every 100 steps and at the end.
void advance(pm::Simulation& sim, std::uint64_t n) {
  for (std::uint64_t k = 0; k < n; ++k) {
    sim.step();
    if (sim.state().step % 100 == 0 || k + 1 == n) {
      const std::string failure = sim.health_check();
      if (!failure.empty())
        throw pm::InstabilityError(failure);
    }
  }
}

std::uint64_t step(py::object self, std::uint64_t n, py::object callback, std::uint64_t every) {
  Plan& p = self.cast<Plan&>();
  pm::Simulation& sim = p.sim();
  // Step numbers stay signed 64-bit integers (numpy int64, TOML): 2**63 steps is refused.
  if (n > std::uint64_t(INT64_MAX) - sim.state().step)
    throw pm::UsageError("step: n = " + std::to_string(n) +
                         " would take the step number past 2**63 - 1");
  if (callback.is_none()) {
    py::gil_scoped_release release;
    advance(sim, n);
    return n;
  }
  if (every == 0)
    throw pm::UsageError("step: every must be at least 1 when a callback is given");
  std::uint64_t done = 0;
  while (done < n) {
    // Up to the next step number that is a multiple of `every`, without the GIL.
    const std::uint64_t now = sim.state().step;
    const std::uint64_t chunk = std::min(n - done, every - now % every);
    {
      py::gil_scoped_release release;
      advance(sim, chunk);
    }
    done += chunk;
    if (sim.state().step % every == 0) {
      py::object r = callback(self);
      if (r.ptr() == Py_False)
        break;
    }
  }
  return done;
}

py::dict run(py::object self, std::optional<std::string> out_dir, bool overwrite, bool progress,
             bool verbose, py::object callback, std::uint64_t every, double checkpoint_every,
             double checkpoint_wall) {
  Plan& p = self.cast<Plan&>();
  pm::RunOptions o;
  o.overwrite = overwrite;
  o.progress = progress;
  if (!(checkpoint_every >= 0) || !(checkpoint_wall >= 0))
    throw pm::UsageError("run: checkpoint_every and checkpoint_wall must be >= 0 seconds");
  o.checkpoint_every = checkpoint_every;
  o.checkpoint_wall = checkpoint_wall;
  o.out_dir = out_dir.value_or(p.resumed ? "" : ".");
  if (p.resumed) // as `run --restart`: a linked run file, beside the checkpoint by default
    pm::set_resume_options(*p.resumed, o);
  if (!callback.is_none()) {
    if (every == 0)
      throw pm::UsageError("run: every must be at least 1 when a callback is given");
    o.callback_every = every;
    o.callback = [callback, self](const pm::Simulation&) {
      py::gil_scoped_acquire acquire;
      return callback(self).ptr() != Py_False;
    };
  }
  std::ostringstream captured;
  std::ostream& log = verbose || progress ? std::cerr : static_cast<std::ostream&>(captured);
  pm::RunSummary s;
  {
    py::gil_scoped_release release;
    s = pm::run(p.plan, o, log);
  }
  py::dict d;
  d["steps"] = s.steps;
  d["wall_seconds"] = s.wall_seconds;
  d["energy"] = energy_to_dict(s.energy);
  d["output_path"] = s.output_path;
  d["stopped_by_callback"] = s.stopped_by_callback;
  d["checkpoints"] = s.checkpoints;
  d["checkpoint_path"] = s.checkpoints ? py::object(py::str(s.checkpoint_path)) : py::none();
  d["log"] = captured.str();
  return d;
}

py::array_t<double> damage(const Plan& p) {
  const pm::BondSlots& s = p.plan.simulation->state().slots;
  const std::size_t n = p.particles().size();
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  double* w = a.mutable_data();
  for (std::size_t i = 0; i < n; ++i)
    w[i] = s.damage(i);
  return a;
}

py::array_t<std::uint32_t> intact_bonds(const Plan& p) {
  const pm::BondSlots& s = p.plan.simulation->state().slots;
  const std::size_t n = p.particles().size();
  std::vector<std::uint32_t> rows;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t slot = s.slot(i, k);
      if (s.bond_class[slot] != 0 && s.neighbour[slot] > i) {
        rows.push_back(std::uint32_t(i));
        rows.push_back(s.neighbour[slot]);
        rows.push_back(s.bond_class[slot]);
      }
    }
  py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(rows.size() / 3), py::ssize_t(3)});
  std::copy(rows.begin(), rows.end(), a.mutable_data());
  return a;
}

py::dict probe_forces(const Plan& p) {
  py::dict d;
  const int dim = p.particles().dim;
  for (const pm::ResolvedProbe& probe : p.plan.probes) {
    const pm::Vec3 f = pm::probe_force(probe, p.particles());
    py::array_t<double> a(dim);
    for (int c = 0; c < dim; ++c)
      a.mutable_data()[c] = f[c];
    d[py::str(probe.name)] = a;
  }
  return d;
}

py::dict groups(const Plan& p) {
  py::dict d;
  for (const pm::Group& g : p.plan.simulation->model().groups)
    d[py::str(g.name)] = vector_to_array(g.particles);
  return d;
}

py::array_t<double> masses(const Plan& p) {
  const pm::Particles& x = p.particles();
  const pm::Model& model = p.plan.simulation->model();
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    a.mutable_data()[i] = pm::particle_mass(model, x, i);
  return a;
}

py::dict time_step_dict(const pm::TimeStepSpec& t) {
  py::dict d;
  d["safety"] = t.safety;
  d["max_compression"] = t.max_compression;
  d["dt"] = t.dt ? py::object(py::float_(*t.dt)) : py::object(py::none());
  return d;
}

} // namespace

py::dict break_events_to_dict(const std::vector<pm::BreakEvent>& events) {
  const auto k = static_cast<py::ssize_t>(events.size());
  py::array_t<double> time(k), stretch(k), energy(k), midpoint({k, py::ssize_t(3)});
  py::array_t<std::uint64_t> step(k);
  py::array_t<std::uint32_t> i(k), j(k), slot(k);
  py::array_t<std::uint8_t> cls(k);
  for (py::ssize_t e = 0; e < k; ++e) {
    const pm::BreakEvent& b = events[std::size_t(e)];
    time.mutable_data()[e] = b.time;
    step.mutable_data()[e] = b.step;
    i.mutable_data()[e] = b.i;
    j.mutable_data()[e] = b.j;
    slot.mutable_data()[e] = b.slot;
    cls.mutable_data()[e] = b.bond_class;
    for (int c = 0; c < 3; ++c)
      midpoint.mutable_data()[3 * e + c] = b.midpoint[c];
    stretch.mutable_data()[e] = b.stretch;
    energy.mutable_data()[e] = b.energy;
  }
  py::dict d;
  d["time"] = time;
  d["step"] = step;
  d["i"] = i;
  d["j"] = j;
  d["slot"] = slot;
  d["class"] = cls;
  d["midpoint"] = midpoint;
  d["stretch"] = stretch;
  d["energy"] = energy;
  return d;
}

void bind_case(py::module_& m) {
  py::class_<Case>(m, "Case", "A case file read and checked, bond targets resolved.")
      .def_property_readonly("name", [](const Case& c) { return c.file.name; })
      .def_property_readonly("path", [](const Case& c) { return c.file.path; })
      .def_property_readonly("end_time", [](const Case& c) { return c.file.end_time; })
      .def_property_readonly(
          "lattice", [](const Case& c) { return pm::to_string(c.file.model.specimen.lattice); })
      .def_property_readonly(
          "dim", [](const Case& c) { return pm::lattice_dim(c.file.model.specimen.lattice); })
      .def_property_readonly("r0", [](const Case& c) { return c.file.model.specimen.r0; })
      .def_property_readonly("thickness",
                             [](const Case& c) { return c.file.model.specimen.thickness; })
      .def_property_readonly("time_step",
                             [](const Case& c) { return time_step_dict(c.file.time_step); })
      .def_property_readonly(
          "resolved_toml", [](const Case& c) { return c.file.resolved_toml; },
          "The case with every default written in (what the run file stores, "
          "before the values derived at run time).")
      .def(
          "to_dict", [](const Case& c) { return table_to_dict(c.table); },
          "The case as given (after overrides), as nested dicts; load_case(d) reads it back.")
      .def(
          "plan",
          [](const Case& c) {
            return Plan{pm::make_run_plan(c.file), std::nullopt};
          },
          "Builds the model and chooses dt: a Plan, ready to step or run.")
      .def("__repr__", [](const Case& c) {
        return "<pmfrag.Case '" + c.file.name + "' from " + c.file.path + ">";
      });

  m.def("load_case", &load_any, py::arg("source"), py::arg("overrides") = py::none(),
        py::arg("path") = py::none(),
        "Reads a case from a file path or a dict, applies overrides ({\"run.end_time\": 1e-5, "
        "\"bond[0].k\": 1e8} or nested dicts merged key by key; None removes a key), checks it "
        "and resolves bond targets. path names a dict case in messages (default '<dict>').");
  m.def("load_case_text", &load_text, py::arg("text"), py::arg("path") = "<text>",
        py::arg("overrides") = py::none(), "Reads a case from TOML text.");

  py::class_<Plan>(m, "Plan", "A run ready to start: model, dt, probes, schedule, counts.")
      .def_property_readonly("name", [](const Plan& p) { return p.plan.source.name; })
      .def_property_readonly("counts", [](const Plan& p) { return counts_to_dict(p.plan.counts); })
      .def_property_readonly("dt", [](const Plan& p) { return p.plan.time_step.dt; })
      .def_property_readonly("stable_bound",
                             [](const Plan& p) { return p.plan.time_step.stable.bound; })
      .def_property_readonly("margin", [](const Plan& p) { return p.plan.time_step.margin(); })
      .def_property_readonly("contact_stiffness",
                             [](const Plan& p) { return p.plan.time_step.contact_stiffness; })
      .def_property_readonly("steps", [](const Plan& p) { return p.plan.steps; })
      .def_property_readonly("end_time", [](const Plan& p) { return p.plan.source.end_time; })
      .def_property_readonly("warnings", [](const Plan& p) { return p.plan.warnings; })
      .def_property_readonly("memory_bytes", [](const Plan& p) { return p.plan.memory_bytes; })
      .def_property_readonly("bytes_per_frame",
                             [](const Plan& p) { return p.plan.bytes_per_frame; })
      .def_property_readonly("frame_times",
                             [](const Plan& p) { return p.plan.schedule.frame_times; })
      .def_property_readonly("series_interval",
                             [](const Plan& p) { return p.plan.schedule.series_interval; })
      .def_property_readonly("series_rows",
                             [](const Plan& p) { return p.plan.schedule.series_rows; })
      .def_property_readonly("probe_names",
                             [](const Plan& p) {
                               std::vector<std::string> n;
                               for (const auto& probe : p.plan.probes)
                                 n.push_back(probe.name);
                               return n;
                             })
      .def_property_readonly("kernel", [](Plan& p) { return std::string(p.sim().kernel_name()); })
      .def_property_readonly("dim", [](const Plan& p) { return p.particles().dim; })
      .def_property_readonly("n", [](const Plan& p) { return p.particles().size(); })
      .def_property_readonly("r0", [](Plan& p) { return p.sim().model().r0; })
      .def_property_readonly("thickness", [](Plan& p) { return p.sim().model().thickness; })
      .def_property_readonly("phase_names", [](Plan& p) { return p.sim().model().phase_names; })
      .def_property_readonly(
          "resolved_toml",
          [](const Plan& p) { return pm::resolved_case_toml(p.plan, pm::thread_count()); })
      .def(
          "summary",
          [](const Plan& p) {
            std::ostringstream s;
            pm::print_plan(p.plan, s);
            return s.str();
          },
          "The header `pmfrag check` and `pmfrag run` print.")
      // The evolving state.
      .def_property_readonly("time", [](Plan& p) { return p.sim().state().time; })
      .def_property_readonly("current_step", [](Plan& p) { return p.sim().state().step; })
      .def_property_readonly("broken_bonds", [](Plan& p) { return p.sim().state().broken_bonds; })
      .def(
          "positions",
          [](const Plan& p) {
            return soa_to_array(p.particles().x, p.particles().dim, p.particles().size());
          },
          "Positions [m], a new (n, dim) float64 array (a copy).")
      .def(
          "velocities",
          [](const Plan& p) {
            return soa_to_array(p.particles().v, p.particles().dim, p.particles().size());
          },
          "Velocities [m/s], a new (n, dim) float64 array (a copy).")
      .def(
          "forces",
          [](const Plan& p) {
            return soa_to_array(p.particles().f, p.particles().dim, p.particles().size());
          },
          "Net interparticle forces [N] of the last force evaluation, (n, dim) (a copy).")
      .def("damage", &damage, "1 - intact / initial bonds of each particle, (n,) (a copy).")
      .def(
          "phase", [](const Plan& p) { return vector_to_array(p.particles().phase); },
          "Phase index of each particle (into phase_names), (n,) uint8.")
      .def("masses", &masses, "Mass of each particle [kg], (n,).")
      .def("groups", &groups, "Particle indices of each group: {name: uint32 array}.")
      .def("intact_bonds", &intact_bonds, "Intact bonds as rows (i, j, class), i < j, (b, 3).")
      .def("probe_forces", &probe_forces,
           "{probe name: net interparticle force [N], (dim,)} at the current state.")
      .def(
          "energy", [](Plan& p) { return energy_to_dict(p.sim().energy()); },
          "The energy ledger [J]: kinetic, bond, contact, broken, work, initial, residual, scale.")
      .def(
          "take_break_events",
          [](Plan& p) { return break_events_to_dict(p.sim().take_break_events()); },
          "Bonds broken since the last call, as numpy columns (the run file's /breaks layout); "
          "clears them.")
      .def("step", &step, py::arg("n") = 1, py::arg("callback") = py::none(), py::arg("every") = 1,
           "Advances n steps (without the GIL). With a callback, calls callback(plan) after "
           "every step whose number (current_step) is a multiple of `every`; a callback "
           "returning False stops early. Returns the steps taken.")
      .def("run", &run, py::kw_only(), py::arg("out_dir") = py::none(),
           py::arg("overwrite") = false, py::arg("progress") = false, py::arg("verbose") = false,
           py::arg("callback") = py::none(), py::arg("every") = 0,
           py::arg("checkpoint_every") = 0.0, py::arg("checkpoint_wall") = 0.0,
           "Runs to end_time from the current state, writing OUT_DIR/NAME.h5 (+ .xmf, "
           "_series.csv) like `pmfrag run` (OUT_DIR default '.'); a resumed plan writes the "
           "linked NAME_from_stepK.h5 like `run --restart` (default: the checkpoint's folder). "
           "checkpoint_every / checkpoint_wall [s] write OUT_DIR/NAME.checkpoint.h5 (0: off). "
           "Returns a summary dict.")
      .def_property_readonly(
          "resumed_from",
          [](const Plan& p) {
            return p.resumed ? py::object(py::str(p.resumed->checkpoint_path)) : py::none();
          },
          "The checkpoint a resumed plan continues (None for a plan made from a case).")
      .def("__repr__", [](const Plan& p) {
        return "<pmfrag.Plan '" + p.plan.source.name +
               "': " + std::to_string(p.plan.counts.particles) + " particles, " +
               std::to_string(p.plan.steps) + " steps>";
      });

  m.def("resume", &resume, py::arg("checkpoint"),
        "A Plan put back where a checkpoint left its run (`pmfrag run --restart`): the stored "
        "case rebuilt, the state restored; stepping or run() continues bitwise as if the run "
        "had not stopped.");
}

} // namespace pmpy
