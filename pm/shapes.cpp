#include "shapes.hpp"

#include <stdexcept>

namespace pm {
namespace {

class Box final : public Region {
public:
  Box(int dim, const Vec3& lo, const Vec3& hi) : dim_(dim), b_{lo, hi} {
    for (int d = 0; d < dim; ++d)
      if (!(hi[d] > lo[d])) throw std::invalid_argument("box: upper corner must exceed lower corner");
    if (dim == 2) b_.lo[2] = b_.hi[2] = 0.0;
  }
  bool contains(const Vec3& p, double tol) const override {
    for (int d = 0; d < dim_; ++d)
      if (p[d] < b_.lo[d] - tol || p[d] > b_.hi[d] + tol) return false;
    return true;
  }
  Bounds bounds() const override { return b_; }
  int dim() const override { return dim_; }

private:
  int dim_;
  Bounds b_;
};

} // namespace

RegionPtr make_box(int dim, const Vec3& lo, const Vec3& hi) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("box: dim must be 2 or 3");
  return std::make_shared<Box>(dim, lo, hi);
}

} // namespace pm
