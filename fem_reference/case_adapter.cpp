// case_problem(): pm's specimen, phases, groups and boundaries as a fem::Problem.
#include "fem_reference/case_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "bridge/cauchy_born.hpp"
#include "bridge/elastic_constants.hpp"
#include "bridge/lattice_material.hpp"
#include "pm/errors.hpp"
#include "pm/shapes.hpp"

namespace fem {
namespace {

pm::Vec3 to_vec(const Point& x) {
  return {x[0], x[1], x[2]};
}

std::vector<Polygon> to_polygons(const pm::Outline2D& outline) {
  std::vector<Polygon> out;
  for (const auto& p : outline) {
    Polygon q;
    q.outer.assign(p.outer.begin(), p.outer.end());
    for (const auto& h : p.holes)
      q.holes.emplace_back(h.begin(), h.end());
    out.push_back(std::move(q));
  }
  return out;
}

// u(t) = int_0^t v. A velocity given as the integral of a tabulated acceleration (an
// `acceleration` boundary) cannot be integrated again by TimeFunction, so it is sampled at
// kSamples + 1 uniform times over [0, end_time] and its piecewise-linear interpolant is
// integrated exactly: v is piecewise quadratic and continuous, so the error is
// O((end_time / kSamples)^2 max|a'|) relative, about 1e-9 here; beyond end_time v is held.
pm::TimeFunction displacement_of(const pm::TimeFunction& v, double end_time) {
  try {
    return pm::TimeFunction::integral_of(v, 0.0);
  } catch (const std::invalid_argument&) {
    constexpr int kSamples = 20000;
    std::vector<double> t(kSamples + 1), y(kSamples + 1);
    for (int k = 0; k <= kSamples; ++k) {
      t[std::size_t(k)] = end_time * k / kSamples;
      y[std::size_t(k)] = v(t[std::size_t(k)]);
    }
    return pm::TimeFunction::integral_of(pm::TimeFunction::table(t, y), 0.0);
  }
}

// The constants of one phase: its own (phase, phase) bond type read by the bridge.
Material phase_material(const pm::CaseFile& cf, const pm::PhaseSpec& phase, PlaneModel plane,
                        std::string& note) {
  const auto& spec = cf.model.specimen;
  const auto it = std::find_if(cf.model.bond_types.begin(), cf.model.bond_types.end(),
                               [&](const pm::BondTypeSpec& b) {
                                 return b.phase_a == phase.name && b.phase_b == phase.name;
                               });
  if (it == cf.model.bond_types.end())
    throw pm::ModelError("fem: phase '" + phase.name +
                         "' has no bond type of its own, so the bridge gives it no constants");
  bridge::LatticeMaterial lm;
  lm.lattice = spec.lattice;
  lm.r0 = spec.r0;
  lm.thickness = spec.thickness;
  lm.density = phase.density;
  lm.bond = *it;
  const Eigen::MatrixXd C = bridge::elastic_stiffness(lm);
  std::ostringstream s;
  s.precision(6);
  if (pm::lattice_dim(spec.lattice) == 2) {
    const auto pc = bridge::plate_constants(C);
    s << phase.name << ": E = " << pc.E << " Pa, nu = " << pc.nu
      << " (plane stress; plane strain E = " << pc.E_plane_strain
      << " Pa, nu = " << pc.nu_plane_strain << "), rho = " << phase.density << " kg/m^3 (bond type "
      << it->name << ")";
    note = s.str();
    // The lattice's 3-D Lame constants read as plane stress (a thin plate) or plane strain.
    if (plane == PlaneModel::PlaneStrain)
      return Material::isotropic(pc.E_plane_strain, pc.nu_plane_strain, phase.density);
    return Material::isotropic(pc.E, pc.nu, phase.density);
  }
  if (pm::is_random_network(spec.lattice)) { // isotropic: lambda = mu (affine estimate)
    const double lambda = C(0, 1), mu = C(3, 3);
    const double E = mu * (3 * lambda + 2 * mu) / (lambda + mu);
    const double nu = lambda / (2 * (lambda + mu));
    s << phase.name << ": E = " << E << " Pa, nu = " << nu
      << " (the network's affine estimate, an upper bound), rho = " << phase.density
      << " kg/m^3 (bond type " << it->name << ")";
    note = s.str();
    return Material::isotropic(E, nu, phase.density);
  }
  const auto cc = bridge::cubic_constants(C);
  if (!cc.stable)
    throw pm::ModelError("fem: phase '" + phase.name + "' is an unstable lattice: " + cc.stability);
  s << phase.name << ": cubic C11 = " << cc.C11 << " Pa, C12 = " << cc.C12
    << " Pa, C44 = " << cc.C44 << " Pa (E100 = " << cc.E100 << " Pa, nu100 = " << cc.nu100
    << "), rho = " << phase.density << " kg/m^3 (bond type " << it->name << ")";
  note = s.str();
  return Material::cubic(cc.C11, cc.C12, cc.C44, phase.density);
}

} // namespace

CaseProblem case_problem(const pm::CaseFile& cf, const CaseOptions& options) {
  CaseProblem out;
  const auto& spec = cf.model.specimen;
  const int dim = pm::lattice_dim(spec.lattice);
  Problem& p = out.problem;
  p.dim = dim;
  p.plane = options.plane;
  p.thickness = dim == 2 ? spec.thickness : 1.0;
  const double h = options.mesh_size > 0 ? options.mesh_size : 2 * spec.r0;

  // Materials: one id per phase, in case order.
  for (const auto& phase : cf.model.phases) {
    std::string note;
    p.materials.push_back(phase_material(cf, phase, options.plane, note));
    out.material_names.push_back(phase.name);
    out.material_notes.push_back(note);
  }
  auto phase_id = [&](const std::string& name) {
    const auto it = std::find(out.material_names.begin(), out.material_names.end(), name);
    return static_cast<int>(it - out.material_names.begin());
  };
  struct Inclusion {
    pm::RegionPtr region;
    int id;
  };
  std::vector<Inclusion> inclusions;
  for (const auto& inc : spec.inclusions)
    inclusions.push_back({inc.region, phase_id(inc.phase)});
  const int base = phase_id(spec.base_phase);
  pm::RegionPtr body = spec.shape;
  for (const auto& v : spec.voids)
    body = pm::make_difference(body, v);
  // Cell material by its centre: the last inclusion containing it wins; outside: removed.
  p.material_of = [body, inclusions, base](const Point& x) {
    if (!body->contains(to_vec(x), 0.0))
      return -1;
    int id = base;
    for (const auto& inc : inclusions)
      if (inc.region->contains(to_vec(x), 0.0))
        id = inc.id;
    return id;
  };

  // Geometry.
  const pm::Bounds b = body->bounds();
  if (dim == 2) {
    const auto outline = pm::outline(*body);
    if (!outline || outline->empty())
      throw pm::ModelError("fem: the specimen shape has no polygonal outline to mesh");
    p.mesh.kind = MeshSpec::Kind::Polygons;
    p.mesh.polygons = to_polygons(*outline);
    for (const auto& inc : inclusions) {
      const auto piece = pm::outline(*pm::make_intersection(inc.region, body));
      if (piece && !piece->empty())
        p.mesh.inclusions.push_back(to_polygons(*piece));
    }
    p.mesh.h = h;
  } else {
    // A box mesh of the bounding box; cells whose centre lies outside the body are removed
    // (exact for boxes, a staircase for curved 3-D shapes).
    p.mesh.kind = MeshSpec::Kind::Box;
    for (int d = 0; d < 3; ++d) {
      p.mesh.lo[d] = b.lo[d];
      p.mesh.hi[d] = b.hi[d];
      p.mesh.cells[d] =
          static_cast<unsigned>(std::max(1.0, std::ceil((b.hi[d] - b.lo[d]) / h - 1e-9)));
    }
  }

  // Groups, boundaries, initial velocities.
  for (const auto& g : cf.model.groups) {
    const pm::RegionPtr region = g.region;
    p.groups.push_back({g.name, [region](const Point& x, double tol) {
                          return region->contains(to_vec(x), tol);
                        }});
  }
  for (const auto& c : cf.model.constraints) {
    Dirichlet d;
    d.group = c.group;
    std::array<pm::TimeFunction, 3> u{pm::TimeFunction::constant(0), pm::TimeFunction::constant(0),
                                      pm::TimeFunction::constant(0)};
    for (int k = 0; k < 3; ++k) {
      d.components[k] = k < dim && (c.mask >> k) & 1u;
      if (d.components[k])
        u[k] = displacement_of(c.velocity[k], cf.end_time);
    }
    d.displacement = [u](const Point&, double t) { return Vector{u[0](t), u[1](t), u[2](t)}; };
    p.dirichlet.push_back(std::move(d));
  }
  for (const auto& f : cf.model.force_loads) { // the engine's total force on a group
    Load l;
    l.group = f.group;
    l.kind = Load::Kind::TotalForce;
    std::array<pm::TimeFunction, 3> F{pm::TimeFunction::constant(0), pm::TimeFunction::constant(0),
                                      pm::TimeFunction::constant(0)};
    for (int k = 0; k < dim; ++k)
      if ((f.mask >> k) & 1u)
        F[k] = f.force[k];
    l.force = [F](double t) { return Vector{F[0](t), F[1](t), F[2](t)}; };
    p.loads.push_back(std::move(l));
  }
  for (const auto& iv : cf.model.initial_velocities) {
    InitialVelocity v;
    v.group = iv.group;
    for (int k = 0; k < 3; ++k)
      v.components[k] = k < dim && (iv.mask >> k) & 1u;
    const Vector value{iv.value[0], iv.value[1], iv.value[2]};
    v.value = [value](const Point&, double) { return value; };
    p.initial_velocities.push_back(std::move(v));
  }
  for (const auto& probe : cf.probes) {
    if (probe.kind == pm::ProbeSpec::Kind::Point) {
      out.probe_names.push_back(probe.name);
      out.probe_points.push_back({probe.at[0], probe.at[1], dim == 3 ? probe.at[2] : 0.0});
    } else {
      out.group_probes.push_back(probe.group);
    }
  }
  out.end_time = cf.end_time;
  out.frame_times = cf.output.frame_times;
  if (out.frame_times.empty()) {
    const double interval = cf.output.frame_interval ? *cf.output.frame_interval : cf.end_time / 10;
    for (int k = 0; k * interval <= cf.end_time * (1 + 1e-12); ++k)
      out.frame_times.push_back(k * interval);
  }
  out.series_interval =
      cf.output.series_interval > 0 ? cf.output.series_interval : cf.end_time / 1000;

  // What a linear continuum does not use.
  out.ignored.push_back("[lattice] kind and r0 beyond the constants (the mesh size is " +
                        std::to_string(h) + " m)");
  out.ignored.push_back("[[bond]] p, q, break, critical_stretch, [bond.next] beyond the "
                        "constants: linear elasticity, no fracture");
  for (const auto& bt : cf.model.bond_types)
    if (bt.phase_a != bt.phase_b)
      out.ignored.push_back("[[bond]] '" + bt.name +
                            "': an interface bond type (cells carry "
                            "their phase's constants; interfaces are perfectly bonded)");
  if (cf.model.contacts.mode != pm::ContactMode::Off)
    out.ignored.push_back("[contacts]: no contact in the continuum");
  out.ignored.push_back("[time_step]: the FEM uses its own stable step (power iteration)");
  if (!cf.output.breaks)
    out.ignored.push_back("[output] break_events");
  return out;
}

} // namespace fem
