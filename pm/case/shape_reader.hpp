// Reads a shape table of a case file, e.g. {type = "disc", center = [0, 0], radius = 0.01}.
#pragma once

#include "pm/case/toml_reader.hpp"
#include "pm/region.hpp"

namespace pm {

// Shape types and their keys are listed in doc/case_file.md.
RegionPtr read_shape(TomlReader& t, int dim);

} // namespace pm
