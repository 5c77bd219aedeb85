#include "shape_reader.hpp"

#include "pm/shapes.hpp"

namespace pm {
namespace {

Vec3 point(TomlReader& t, const std::string& key, int dim) {
  const auto v = t.numbers(key, std::size_t(dim));
  Vec3 p{0, 0, 0};
  for (int d = 0; d < dim; ++d) p[d] = v[d];
  return p;
}

} // namespace

RegionPtr read_shape(TomlReader& t, int dim) {
  const std::vector<std::string> types2 = {"rectangle"};
  const std::vector<std::string> types3 = {"box"};
  const std::string type = t.string("type", dim == 2 ? types2 : types3);
  RegionPtr r;
  try {
    if (type == "rectangle" || type == "box") r = make_box(dim, point(t, "lo", dim), point(t, "hi", dim));
  } catch (const std::invalid_argument& e) {
    t.fail_here(e.what());
  }
  t.finish();
  return r;
}

} // namespace pm
