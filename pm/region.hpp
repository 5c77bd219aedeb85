// The interface of a specimen region: a point-membership test and a bounding box. Shapes
// (shapes.hpp) implement it; lattices are cut, phases and groups assigned by it.
#pragma once

#include <memory>

#include "vec.hpp"

namespace pm {

struct Bounds {
  Vec3 lo{0, 0, 0};
  Vec3 hi{0, 0, 0};
};

class Region {
public:
  virtual ~Region() = default;
  // True if p lies inside the region or within distance tol [m] of it.
  virtual bool contains(const Vec3& p, double tol) const = 0;
  virtual Bounds bounds() const = 0;
  virtual int dim() const = 0;
};

using RegionPtr = std::shared_ptr<const Region>;

} // namespace pm
