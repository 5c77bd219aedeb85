#include "model_builder.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "errors.hpp"
#include "network_lattice.hpp"

namespace pm {

PowerLaw resolve_shell_law(const ShellLawSpec& s, double rest_length) {
  if (s.k.has_value() == s.G.has_value())
    throw ModelError("give exactly one of k (stiffness) and G for a bond law");
  if (s.k) {
    if (!(*s.k > 0))
      throw ModelError("bond stiffness k must be positive");
    return PowerLaw::from_stiffness(s.p, s.q, *s.k, rest_length);
  }
  if (!(*s.G > 0))
    throw ModelError("bond coefficient G must be positive");
  return PowerLaw::from_G(s.p, s.q, *s.G, rest_length);
}

double resolve_break_length(const BondTypeSpec& t, const PowerLaw& law, double rest_length) {
  switch (t.rule) {
  case BreakRule::PeakForce:
    return law.peak_distance();
  case BreakRule::CriticalStretch:
    if (!(t.critical_stretch > 0))
      throw ModelError("bond type '" + t.name + "': critical stretch must be positive",
                       "bond." + t.name);
    return rest_length * (1.0 + t.critical_stretch);
  case BreakRule::Never:
    return 1e300;
  }
  return 1e300;
}

// A k or G so extreme that G or H = G r0^(q-p) leaves the normal doubles loses the law: its
// rest length and peak come out 0, inf or NaN (k = 1e-320 N/m once ran with a NaN break
// length). Refused, naming the law's key.
void check_law_fits(const BondTypeSpec& t, int shell, const PowerLaw& law, double rest,
                    double break_length) {
  const double r = law.rest_length();
  if (std::isnormal(law.G) && std::isnormal(law.H) && std::abs(r - rest) <= 1e-9 * rest &&
      break_length >= rest && break_length <= 1e300)
    return;
  const ShellLawSpec& s = shell == 0 ? t.nearest : *t.next;
  std::ostringstream m;
  m << "bond type '" << t.name << "'" << (shell ? " (next-nearest law)" : "") << ": ";
  if (s.k)
    m << "k = " << *s.k << " N/m";
  else
    m << "G = " << s.G.value_or(0.0);
  m << " with p = " << law.p << ", q = " << law.q << " at rest length " << rest
    << " m does not fit in double precision (G = " << law.G << ", H = " << law.H << ", rest length "
    << r << " m, break length " << break_length
    << " m); give k in N/m (SI), a normal positive number of a sensible size";
  throw ModelError(m.str(), "bond." + t.name + ".law");
}

BuiltModel build_model(const ModelSpec& spec, const BuildOptions& options) {
  const SpecimenSpec& sp = spec.specimen;
  if (!sp.shape)
    throw ModelError("the specimen needs a shape");
  const int dim = lattice_dim(sp.lattice);
  if (dim == 2 && !(sp.thickness > 0))
    throw ModelError("a 2-D specimen needs a positive plate thickness");
  if (spec.phases.empty() || spec.phases.size() > 255)
    throw ModelError("between 1 and 255 phases are needed");

  std::map<std::string, int> phase_id;
  for (std::size_t k = 0; k < spec.phases.size(); ++k) {
    if (!(spec.phases[k].density > 0))
      throw ModelError("phase '" + spec.phases[k].name + "': density must be positive");
    if (!phase_id.emplace(spec.phases[k].name, int(k)).second)
      throw ModelError("phase '" + spec.phases[k].name + "' is defined twice");
  }
  auto phase_of = [&](const std::string& name) {
    auto it = phase_id.find(name);
    if (it == phase_id.end())
      throw ModelError("unknown phase '" + name + "'");
    return it->second;
  };

  // 1. Lattice sites in the shape, phases by region, voids removed.
  //    A random network is made in the shape minus its voids (network_lattice.hpp) and
  //    carries per-bond rest lengths and Voronoi weights and per-site masses.
  const bool network = is_random_network(sp.lattice);
  LatticeSites sites;
  NetworkLattice net;
  if (network) {
    if (spec.site_jitter.fraction != 0.0)
      throw ModelError("site jitter perturbs a regular lattice; a random network (" +
                           to_string(sp.lattice) + ") is disordered already",
                       "heterogeneity");
    net = make_network_lattice(sp);
    sites = std::move(net.sites);
  } else {
    try {
      sites = generate_lattice(sp.lattice, sp.r0, *sp.shape, sp.rotation_deg);
    } catch (const std::invalid_argument& e) {
      throw ModelError(std::string("specimen: ") + e.what(), "specimen");
    }
  }
  const double tol = 1e-6 * sp.r0;
  const std::size_t n_all = sites.size();
  std::vector<int> phase(n_all, phase_of(sp.base_phase));
  for (const PhaseRegionSpec& inc : sp.inclusions) {
    const int ph = phase_of(inc.phase);
    for (std::size_t i = 0; i < n_all; ++i)
      if (inc.region->contains(sites.position[i], tol))
        phase[i] = ph;
  }
  // A network's sites are outside the voids by construction: nothing to remove.
  const std::vector<RegionPtr> no_voids;
  const std::vector<RegionPtr>& removing = network ? no_voids : sp.voids;
  std::vector<std::int64_t> new_id(n_all, -1);
  std::size_t n = 0;
  for (std::size_t i = 0; i < n_all; ++i) {
    bool removed = false;
    for (const RegionPtr& v : removing)
      removed = removed || v->contains(sites.position[i], tol);
    if (!removed)
      new_id[i] = std::int64_t(n++);
  }
  if (n == 0)
    throw ModelError("the specimen holds no particles (check the shape, r0 and the voids)",
                     "specimen");

  BuiltModel out;
  Model& model = out.model;
  State& state = out.state;
  model.r0 = sp.r0;
  model.thickness = dim == 2 ? sp.thickness : 0.0;
  for (const PhaseSpec& ph : spec.phases)
    model.phase_names.push_back(ph.name);
  Particles& p = state.particles;
  p.resize(dim, n);
  for (std::size_t i = 0; i < n_all; ++i) {
    if (new_id[i] < 0)
      continue;
    const std::size_t me = std::size_t(new_id[i]);
    for (int d = 0; d < dim; ++d)
      p.x[d][me] = sites.position[i][d];
    p.phase[me] = std::uint8_t(phase[i]);
  }

  // 2. Bond classes: one per (bond type, shell), created on first use.
  const int nphase = int(spec.phases.size());
  std::vector<int> type_of_pair(std::size_t(nphase * nphase), -1);
  for (std::size_t t = 0; t < spec.bond_types.size(); ++t) {
    const BondTypeSpec& bt = spec.bond_types[t];
    const int a = phase_of(bt.phase_a), b = phase_of(bt.phase_b);
    for (int pair : {a * nphase + b, b * nphase + a}) {
      if (type_of_pair[pair] >= 0 && type_of_pair[pair] != int(t))
        throw ModelError("phases '" + bt.phase_a + "' and '" + bt.phase_b +
                             "' have two bond types ('" + spec.bond_types[type_of_pair[pair]].name +
                             "' and '" + bt.name + "')",
                         "bond." + bt.name);
      type_of_pair[pair] = int(t);
    }
    if (bt.target)
      throw ModelError("bond type '" + bt.name +
                           "' is given by target properties (E, sigma_t): open the case "
                           "with pm::open_case_file (open/open_case.hpp), which calibrates it",
                       "bond." + bt.name);
    if (lattice_shells(sp.lattice) == 2 && !bt.next)
      throw ModelError("bond type '" + bt.name +
                           "': the bcc3d lattice needs a next-nearest law ([bond.next])",
                       "bond." + bt.name);
  }
  constexpr int kContactOnly = -2; // type_of_pair: the pair touches without a bond
  for (const auto& [pa, pb] : spec.contact_only_pairs) {
    const int a = phase_of(pa), b = phase_of(pb);
    for (int pair : {a * nphase + b, b * nphase + a}) {
      if (type_of_pair[pair] >= 0)
        throw ModelError("phases '" + pa + "' and '" + pb +
                             "' have a bond type and are declared contact-only",
                         "contact_pair." + pa + "-" + pb);
      type_of_pair[pair] = kContactOnly;
    }
  }
  if (!spec.contact_only_pairs.empty() && spec.contacts.mode == ContactMode::Off)
    throw ModelError("contact-only phase pairs need contacts: set [contacts] mode = \"paper\" "
                     "or \"dynamic\"",
                     "contact_pair." + spec.contact_only_pairs[0].first + "-" +
                         spec.contact_only_pairs[0].second);
  std::map<std::pair<int, int>, int> class_of; // (type, shell) -> class id
  auto class_for = [&](int type, int shell) {
    auto it = class_of.find({type, shell});
    if (it != class_of.end())
      return it->second;
    const BondTypeSpec& bt = spec.bond_types[type];
    const double rest = shell_distance(sp.lattice, sp.r0, shell);
    BondClass c;
    c.type_name = bt.name;
    c.shell = shell;
    try {
      c.law = resolve_shell_law(shell == 0 ? bt.nearest : *bt.next, rest);
      c.rest_length = rest;
      c.break_length = resolve_break_length(bt, c.law, rest);
    } catch (const ModelError& e) {
      throw ModelError("bond type '" + bt.name + "': " + e.what(), "bond." + bt.name);
    } catch (const std::invalid_argument& e) { // from PowerLaw: exponents, non-finite G or H
      throw ModelError("bond type '" + bt.name + "': " + e.what(), "bond." + bt.name);
    }
    check_law_fits(bt, shell, c.law, rest, c.break_length);
    if (model.classes.size() >= 255)
      throw ModelError("more than 254 bond classes");
    const int id = model.classes.add(c);
    class_of[{type, shell}] = id;
    return id;
  };

  // Touching phase pairs without a bond type, with how many bonds they would have (half list).
  std::map<std::pair<int, int>, std::size_t> missing_pairs;
  BondSlots& slots = state.slots;
  slots.resize(n, sites.stride);
  if (network) {
    slots.rest_scale.assign(slots.neighbour.size(), 1.0);
    slots.stiffness_scale.assign(slots.neighbour.size(), 1.0);
    slots.break2.assign(slots.neighbour.size(), 1e300);
  }
  for (std::size_t i = 0; i < n_all; ++i) {
    if (new_id[i] < 0)
      continue;
    const std::size_t me = std::size_t(new_id[i]);
    int count = 0;
    for (int k = 0; k < sites.stride; ++k) {
      const std::size_t s = i * sites.stride + k;
      const std::size_t out_s = slots.slot(me, k);
      const std::uint32_t j = sites.neighbour[s];
      if (sites.shell[s] == 0 || new_id[j] < 0)
        continue;
      const int type = type_of_pair[phase[i] * nphase + phase[j]];
      if (type == kContactOnly)
        continue;
      if (type < 0) {
        if (i < j)
          ++missing_pairs[{std::min(phase[i], phase[j]), std::max(phase[i], phase[j])}];
        continue;
      }
      slots.neighbour[out_s] = std::uint32_t(new_id[j]);
      const int c = class_for(type, sites.shell[s] - 1);
      slots.bond_class[out_s] = std::uint8_t(c);
      if (network) { // the bond's own rest length s r0 and break length s r_break
        const double br = model.classes.classes[c].break_length;
        slots.rest_scale[out_s] = net.rest_scale[s];
        slots.stiffness_scale[out_s] = net.weight[s];
        slots.break2[out_s] = br >= 1e150 ? 1e300 : std::pow(net.rest_scale[s] * br, 2);
      }
      ++count;
    }
    slots.initial_count[me] = std::uint8_t(count);
  }

  if (!missing_pairs.empty()) {
    std::string what = "no bond type for touching phases:";
    for (const auto& [pair, count] : missing_pairs)
      what += " '" + spec.phases[pair.first].name + "' and '" + spec.phases[pair.second].name +
              "' (" + std::to_string(count) + " neighbour pairs; add a [[bond]] with phases = ['" +
              spec.phases[pair.first].name + "', '" + spec.phases[pair.second].name +
              "'], or a [[contact_pair]] if they only touch)";
    throw ModelError(what);
  }

  // 3. Groups by region.
  std::map<std::string, std::size_t> group_id;
  for (const GroupSpec& g : spec.groups) {
    Group grp;
    grp.name = g.name;
    for (std::size_t i = 0; i < n; ++i)
      if (g.region->contains(p.position(i), tol))
        grp.particles.push_back(std::uint32_t(i));
    if (grp.particles.empty() && !options.allow_empty_groups)
      throw ModelError("group '" + g.name + "' selects no particles", "group." + g.name);
    if (!group_id.emplace(g.name, model.groups.size()).second)
      throw ModelError("group '" + g.name + "' is defined twice", "group." + g.name);
    model.groups.push_back(std::move(grp));
  }
  auto group_of = [&](const std::string& name) {
    auto it = group_id.find(name);
    if (it == group_id.end())
      throw ModelError("unknown group '" + name + "'");
    return it->second;
  };

  // 4. Motion classes: (phase, constrained components). Mass = density * site measure (* t).
  const double measure = site_measure(sp.lattice, sp.r0) * (dim == 2 ? sp.thickness : 1.0);
  std::vector<std::uint8_t> mask(n, 0);
  for (const ConstraintSpec& c : spec.constraints) {
    VelocityConstraint vc;
    vc.name = c.name;
    vc.group = group_of(c.group);
    vc.mask = c.mask;
    vc.velocity = c.velocity;
    if (c.mask == 0 || (c.mask >> dim) != 0)
      throw ModelError("boundary condition '" + c.name + "' prescribes no valid component",
                       "boundary." + c.name);
    for (std::uint32_t i : model.groups[vc.group].particles) {
      if (mask[i] & c.mask)
        throw ModelError("boundary condition '" + c.name +
                             "' prescribes a component another condition already prescribes",
                         "boundary." + c.name);
      mask[i] |= c.mask;
    }
    model.constraints.push_back(vc);
  }
  for (const ForceLoadSpec& f : spec.force_loads) {
    GroupForce gf;
    gf.name = f.name;
    gf.group = group_of(f.group);
    gf.mask = f.mask;
    gf.force = f.force;
    if (f.mask == 0 || (f.mask >> dim) != 0)
      throw ModelError("force boundary '" + f.name + "' loads no valid component",
                       "boundary." + f.name);
    for (std::uint32_t i : model.groups[gf.group].particles)
      if (mask[i] & f.mask)
        throw ModelError("force boundary '" + f.name +
                             "' loads a component a velocity condition prescribes (the force "
                             "would do nothing)",
                         "boundary." + f.name);
    model.group_forces.push_back(gf);
  }
  std::map<std::pair<int, int>, int> motion_of;
  for (std::size_t i = 0; i < n; ++i) {
    const auto key = std::make_pair(int(p.phase[i]), int(mask[i]));
    auto it = motion_of.find(key);
    if (it == motion_of.end()) {
      MotionClass mc;
      mc.phase = p.phase[i];
      mc.constrained_mask = mask[i];
      mc.mass = spec.phases[p.phase[i]].density * measure;
      for (int d = 0; d < 3; ++d)
        mc.inv_mass[d] = (mask[i] >> d & 1) || d >= dim ? 0.0 : 1.0 / mc.mass;
      if (model.motion.size() >= 255)
        throw ModelError("too many motion classes");
      it = motion_of.emplace(key, int(model.motion.size())).first;
      model.motion.push_back(mc);
    }
    p.motion[i] = std::uint8_t(it->second);
  }
  if (network) { // m_i = rho V_i: the clipped Voronoi cell as a scale of the site measure
    model.mass_scale.resize(n);
    for (std::size_t i = 0; i < n_all; ++i)
      if (new_id[i] >= 0)
        model.mass_scale[std::size_t(new_id[i])] = net.mass_scale[i];
  }

  // 5. Initial velocities, then prescribed velocities at t = 0 (so that the constraint
  //    holds from the first step on).
  for (const InitialVelocitySpec& iv : spec.initial_velocities) {
    const std::size_t g = group_of(iv.group);
    for (std::uint32_t i : model.groups[g].particles)
      for (int d = 0; d < dim; ++d)
        if (iv.mask >> d & 1)
          p.v[d][i] = iv.value[d];
  }
  for (const VelocityConstraint& c : model.constraints)
    for (std::uint32_t i : model.groups[c.group].particles)
      for (int d = 0; d < dim; ++d)
        if (c.mask >> d & 1)
          p.v[d][i] = c.velocity[d](0.0);

  model.contacts = spec.contacts;
  if (network && model.contacts.mode != ContactMode::Off &&
      !(model.contacts.law.activation < sp.network.min_distance * sp.r0))
    throw ModelError("contacts: the activation distance " +
                         std::to_string(model.contacts.law.activation) +
                         " m is not below the random network's minimum site distance " +
                         std::to_string(sp.network.min_distance * sp.r0) +
                         " m: unbonded neighbours would repel at t = 0",
                     "contacts");
  if (!(spec.local_damping >= 0.0 && spec.local_damping < 1.0))
    throw ModelError("local damping must be in [0, 1)", "damping");
  model.local_damping = spec.local_damping;
  if (model.contacts.mode != ContactMode::Off && model.contacts.law.stiffness == 0.0) {
    // Default: the stiffest bond at rest, so that contacts do not shrink the time step.
    for (std::size_t c = 1; c < model.classes.size(); ++c) {
      const BondClass& b = model.classes.classes[c];
      model.contacts.law.stiffness =
          std::max(model.contacts.law.stiffness, b.law.stiffness(b.rest_length));
    }
  }
  apply_site_jitter(spec.site_jitter, model, state); // before the strength draws use its lengths
  apply_strength_disorder(spec.strength_disorder, model, state);
  model.classes.finalize();
  return out;
}

} // namespace pm
