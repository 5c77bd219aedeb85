// run_fem_command(): parse, read the case, build the FEM problem, solve, write, summarise.
#include "fem_reference/fem_cli.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "fem_reference/case_adapter.hpp"
#include "fem_reference/elastic_model.hpp"
#include "fem_reference/hdf5_output.hpp"
#include "open/open_case.hpp"
#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/run/option_values.hpp"

namespace fem {

const char* const kFemUsage =
    "usage: pmfrag fem static CASE.toml [options]\n"
    "       pmfrag fem dynamic CASE.toml [options]\n"
    "options:\n"
    "  --out DIR          output directory (default: .)\n"
    "  --refine N         global refinements of the mesh (default 0)\n"
    "  --degree 1|2       element degree Q1 or Q2 (default 1)\n"
    "  --mesh-size H      element size [m] before refinement (default 2 r0)\n"
    "  --plane stress|strain  2-D reading (default stress, what pm's 2-D runs stand for)\n"
    "  --threads N        threads for assembly and matrix-vector products\n"
    "static: boundary velocities are integrated to the end time (u = int_0^T v dt);\n"
    "dynamic: explicit central differences to the case's end time.\n";

namespace {

struct Options {
  std::string mode, case_path, out_dir = ".";
  unsigned refine = 0, degree = 1, threads = 0;
  double mesh_size = 0;
  PlaneModel plane = PlaneModel::PlaneStress;
};

Options parse(const std::vector<std::string>& args) {
  Options o;
  if (args.empty())
    throw pm::UsageError("expected 'static' or 'dynamic'");
  o.mode = args[0];
  if (o.mode != "static" && o.mode != "dynamic")
    throw pm::UsageError("unknown mode '" + o.mode + "' (expected static or dynamic)");
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& { return pm::option_value(args, i); };
    if (a == "--out")
      o.out_dir = value();
    else if (a == "--refine")
      o.refine = pm::option_count(a, value(), 1000000);
    else if (a == "--degree") {
      o.degree = pm::option_count(a, value(), 1000000);
      if (o.degree < 1 || o.degree > 2)
        throw pm::UsageError("--degree: expected 1 or 2");
    } else if (a == "--threads")
      o.threads = pm::option_count(a, value(), 1000000);
    else if (a == "--mesh-size") {
      const std::string& v = value();
      try {
        o.mesh_size = std::stod(v);
      } catch (const std::exception&) {
        o.mesh_size = -1;
      }
      if (!(o.mesh_size > 0))
        throw pm::UsageError("--mesh-size: expected a positive length, got '" + v + "'");
    } else if (a == "--plane") {
      const std::string& v = value();
      if (v == "stress")
        o.plane = PlaneModel::PlaneStress;
      else if (v == "strain")
        o.plane = PlaneModel::PlaneStrain;
      else
        throw pm::UsageError("--plane: expected stress or strain, got '" + v + "'");
    } else if (!a.empty() && a[0] == '-')
      throw pm::UsageError("unknown option '" + a + "'");
    else if (o.case_path.empty())
      o.case_path = a;
    else
      throw pm::UsageError("more than one case file given");
  }
  if (o.case_path.empty())
    throw pm::UsageError("no case file given");
  return o;
}

std::string vec(const Vector& v, int dim) {
  std::ostringstream s;
  s << std::setprecision(6) << "(" << v[0] << ", " << v[1];
  if (dim == 3)
    s << ", " << v[2];
  s << ")";
  return s.str();
}

std::string voigt(const Voigt& v, int dim) {
  std::ostringstream s;
  s << std::setprecision(5);
  if (dim == 2)
    s << "xx " << v[0] << ", yy " << v[1] << ", xy " << v[5] << ", zz " << v[2];
  else
    s << "xx " << v[0] << ", yy " << v[1] << ", zz " << v[2] << ", yz " << v[3] << ", xz " << v[4]
      << ", xy " << v[5];
  return s.str();
}

int run(const Options& o, std::ostream& out, std::ostream& err) {
  const pm::CaseFile cf = pm::open_case_file(o.case_path);
  CaseOptions copt;
  copt.mesh_size = o.mesh_size;
  copt.plane = o.plane;
  CaseProblem cp = case_problem(cf, copt);
  if (o.mode == "static" && !cp.problem.initial_velocities.empty())
    cp.ignored.push_back("[[initial_velocity]]: a static solve has no inertia");
  if (o.mode == "static")
    cp.ignored.push_back("[output] frame and series times: one static state");
  if (o.threads > 0)
    set_thread_limit(o.threads);
  Discretisation disc;
  disc.degree = o.degree;
  disc.refine = o.refine;

  const auto t_start = std::chrono::steady_clock::now();
  auto model = make_model(cp.problem, disc);
  const MeshStats& ms = model->mesh_stats();
  const int dim = ms.dim;
  out << "pmfrag fem " << o.mode << ": case '" << cf.name << "' (" << cf.path << ")\n"
      << "  " << dim << "-D";
  if (dim == 2)
    out << (cp.problem.plane == PlaneModel::PlaneStress ? " plane stress" : " plane strain")
        << ", thickness " << cp.problem.thickness << " m";
  out << ", Q" << ms.degree << ", " << ms.cells << " cells, " << ms.dofs << " DoFs ("
      << ms.constrained_dofs << " prescribed), h " << ms.h_min << " .. " << ms.h_max << " m\n";
  if (ms.mesher_levels > 0)
    out << "  gmsh meshed at " << (1u << ms.mesher_levels) << " x the element size, then "
        << ms.mesher_levels << " automatic global refinement(s)\n";
  for (const auto& n : cp.material_notes)
    out << "  material " << n << "\n";
  for (std::size_t g = 0; g < model->group_names().size(); ++g)
    out << "  group " << model->group_names()[g] << ": " << ms.group_faces[g] << " faces\n";
  for (const auto& i : cp.ignored)
    out << "  ignored: " << i << "\n";

  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec)
    throw pm::OutputError("fem: cannot create output directory '" + o.out_dir +
                          "': " + ec.message());
  const std::string stem =
      (std::filesystem::path(o.out_dir) / (cf.name + "_fem_" + o.mode)).string();

  FemRecord rec;
  rec.mode = o.mode;
  rec.case_path = cf.path;
  rec.case_toml = cf.resolved_toml;
  rec.mesh = ms;
  rec.material_names = cp.material_names;
  rec.material_notes = cp.material_notes;
  std::vector<std::string> files;
  if (o.mode == "static") {
    StaticOptions sopt;
    sopt.time = cp.end_time;
    rec.solve = model->solve_static(sopt);
    model->write_vtu(stem + ".vtu", cp.end_time);
    files.push_back(stem + ".vtu");
  } else {
    DynamicOptions dopt;
    dopt.end_time = cp.end_time;
    dopt.sample_interval = cp.series_interval;
    dopt.probes = cp.probe_points;
    dopt.frame_times = cp.frame_times;
    std::vector<std::pair<double, std::string>> frames;
    dopt.on_frame = [&](double t, unsigned k) {
      std::ostringstream name;
      name << stem << "_" << std::setw(4) << std::setfill('0') << k << ".vtu";
      model->write_vtu(name.str(), t);
      frames.emplace_back(t, name.str());
    };
    const bool live = &err == &std::cerr && ::isatty(2);
    dopt.on_progress = [&](double t, double end) {
      if (live)
        err << "\r  t = " << std::setprecision(4) << t << " s of " << end << " s ("
            << std::setprecision(3) << 100 * t / end << " %)" << std::flush;
    };
    rec.dynamic = model->run_dynamic(dopt);
    if (live)
      err << "\n";
    // ParaView's collection of the frames.
    const std::string pvd = stem + ".pvd";
    std::ofstream f(pvd);
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    f << std::setprecision(17);
    for (const auto& [t, name] : frames)
      f << "  <DataSet timestep=\"" << t << "\" part=\"0\" file=\""
        << std::filesystem::path(name).filename().string() << "\"/>\n";
    f << "</Collection>\n</VTKFile>\n";
    if (!f)
      throw pm::OutputError("fem: cannot write " + pvd);
    files.push_back(pvd + " (" + std::to_string(frames.size()) + " frames)");
  }
  rec.point_names = cp.probe_names;
  rec.points = cp.probe_points;
  for (const Point& p : cp.probe_points) {
    rec.point_displacement.push_back(model->displacement(p));
    rec.point_stress.push_back(model->stress(p));
  }
  rec.reactions = model->reactions();
  write_fem_h5(stem + ".h5", rec);
  files.push_back(stem + ".h5");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  out << std::setprecision(4) << "done: " << o.mode << " in " << wall << " s\n";
  if (rec.solve)
    out << "  " << rec.solve->solver << ": " << rec.solve->iterations << " iterations, residual "
        << rec.solve->residual << " N, " << rec.solve->pinned
        << " DoFs pinned against rigid motion; assembly " << rec.solve->assembly_s << " s, set-up "
        << rec.solve->setup_s + rec.solve->preconditioner_s << " s, solve " << rec.solve->solve_s
        << " s\n";
  if (rec.dynamic) {
    const auto& d = *rec.dynamic;
    out << "  " << d.steps << " steps, dt = " << d.dt
        << " s (stable bound 2/omega_max = " << d.dt_bound << " s, power iteration), "
        << d.dof_updates_per_s / 1e6 << " M DoF-updates/s\n"
        << "  energy [J] at the end: kinetic " << d.kinetic.back() << ", strain " << d.strain.back()
        << ", work in " << d.work.back() << "\n";
  }
  for (const auto& r : rec.reactions) {
    const bool probed =
        std::find(cp.group_probes.begin(), cp.group_probes.end(), r.group) != cp.group_probes.end();
    out << "  reaction on " << r.group << (probed ? " (probe)" : "") << ": " << vec(r.force, dim)
        << " N\n";
  }
  for (std::size_t i = 0; i < rec.points.size(); ++i)
    out << "  point " << rec.point_names[i] << " " << vec(rec.points[i], dim)
        << ": u = " << vec(rec.point_displacement[i], dim) << " m, stress [Pa] "
        << voigt(rec.point_stress[i], dim) << "\n";
  for (const auto& f : files)
    out << "  wrote " << f << "\n";
  return pm::kExitOk;
}

} // namespace

int run_fem_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      out << kFemUsage;
      return pm::kExitOk;
    }
    return run(parse(args), out, err);
  } catch (const pm::UsageError&) {
    throw; // the caller points at `pmfrag fem --help`
  } catch (const pm::Error& e) {
    err << "pmfrag fem: " << e.kind() << ": " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    err << "pmfrag fem: internal error: " << e.what() << "\n";
    return pm::kExitInternal;
  }
}

} // namespace fem
