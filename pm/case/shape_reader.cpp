#include "shape_reader.hpp"

#include "pm/shapes.hpp"

namespace pm {
namespace {

Vec3 point(TomlReader& t, const std::string& key, int dim) {
  const auto v = t.numbers(key, std::size_t(dim));
  Vec3 p{0, 0, 0};
  for (int d = 0; d < dim; ++d)
    p[d] = v[d];
  return p;
}

Point2 point2(TomlReader& t, const std::string& key) {
  const auto v = t.numbers(key, 2);
  return {v[0], v[1]};
}

std::vector<Point2> vertices(TomlReader& t) {
  toml::node* n = t.raw().get("vertices");
  if (!n || !n->is_array())
    t.fail_here("missing required key 'vertices' (an array of [x, y])");
  std::vector<Point2> out;
  for (toml::node& e : *n->as_array()) {
    const toml::array* a = e.as_array();
    if (!a || a->size() != 2)
      t.fail("vertices", "expected an array of [x, y] pairs");
    Point2 p{};
    for (std::size_t d = 0; d < 2; ++d) {
      const toml::node& c = (*a)[d];
      if (auto x = c.value_exact<double>())
        p[d] = *x;
      else if (auto i = c.value_exact<int64_t>())
        p[d] = double(*i);
      else
        t.fail("vertices", "expected numbers in the [x, y] pairs");
    }
    out.push_back(p);
  }
  t.mark_used("vertices");
  return out;
}

} // namespace

RegionPtr read_shape(TomlReader& t, int dim) {
  static const std::vector<std::string> types2 = {
      "rectangle", "polygon", "hexagon", "disc", "ellipse", "union", "difference", "intersection"};
  static const std::vector<std::string> types3 = {"box",   "sphere",     "cylinder",
                                                  "union", "difference", "intersection"};
  const std::string type = t.string("type", dim == 2 ? types2 : types3);
  RegionPtr r;
  try {
    if (type == "rectangle" || type == "box") {
      r = make_box(dim, point(t, "lo", dim), point(t, "hi", dim));
    } else if (type == "polygon") {
      r = make_polygon(vertices(t));
    } else if (type == "hexagon") {
      const Point2 c = point2(t, "center");
      const double radius = t.number("radius", positive());
      r = make_regular_hexagon(c, radius, t.number_or("rotation", 0.0));
    } else if (type == "disc") {
      const Point2 c = point2(t, "center");
      r = make_disc(c, t.number("radius", positive()));
    } else if (type == "ellipse") {
      const Point2 c = point2(t, "center");
      const auto ab = t.numbers("semi_axes", 2);
      if (!(ab[0] > 0 && ab[1] > 0))
        t.fail("semi_axes", "expected two positive semi-axes");
      r = make_ellipse(c, {ab[0], ab[1]}, t.number_or("rotation", 0.0));
    } else if (type == "sphere") {
      const Vec3 c = point(t, "center", 3);
      r = make_sphere(c, t.number("radius", positive()));
    } else if (type == "cylinder") {
      const Vec3 c = point(t, "center", 3);
      const Vec3 axis = point(t, "axis", 3);
      const double radius = t.number("radius", positive());
      r = make_cylinder(c, axis, radius, t.number("half_length", positive()));
    } else if (type == "union" || type == "intersection") {
      std::vector<RegionPtr> parts;
      for (TomlReader& s : t.table_array("of"))
        parts.push_back(read_shape(s, dim));
      if (type == "union") {
        r = make_union(parts);
      } else {
        if (parts.size() < 2)
          t.fail("of", "expected at least two shapes to intersect");
        r = parts[0];
        for (std::size_t k = 1; k < parts.size(); ++k)
          r = make_intersection(r, parts[k]);
      }
    } else if (type == "difference") {
      TomlReader from = t.table("from");
      r = read_shape(from, dim);
      for (TomlReader& s : t.table_array("remove"))
        r = make_difference(r, read_shape(s, dim));
    }
  } catch (const std::invalid_argument& e) {
    t.fail_here(e.what()); // the message starts with the shape's name
  }
  t.finish();
  return r;
}

} // namespace pm
