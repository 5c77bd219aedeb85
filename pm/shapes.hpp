// Specimen shapes: primitives and their set operations, as Regions.
#pragma once

#include "region.hpp"

namespace pm {

// Axis-aligned rectangle (dim = 2, z ignored) or box (dim = 3) [m].
RegionPtr make_box(int dim, const Vec3& lo, const Vec3& hi);

} // namespace pm
