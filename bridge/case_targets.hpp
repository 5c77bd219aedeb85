// The bridge applied to a case file: bond types given by target properties (E, sigma_t) are
// calibrated into k, next-shell k and a break rule; every bond type of a case can be
// reported forward (continuum constants of what the case will simulate).
#pragma once

#include <ostream>
#include <string>

#include "pm/case/case_file.hpp"

namespace bridge {

// Resolves every [[bond]] with E and sigma_t by the four-condition calibration, using the
// case's lattice, r0, thickness and the density of the bond's phases (their mean for an
// interface). Appends a [resolved.bonds."NAME"] table per resolved type to cf.resolved_toml
// (targets and the derived k, k_next, break rule), so the run file records both.
// Throws pm::CaseError (file and bond named) when a target cannot be met. Programs open
// cases through pm::open_case_file (open/open_case.hpp), which calls this.
void resolve_bond_targets(pm::CaseFile& cf);

// `pmfrag bridge forward CASE.toml`: the forward report of every bond type of the case.
int forward_case(const std::string& path, std::ostream& out, std::ostream& err);

} // namespace bridge
