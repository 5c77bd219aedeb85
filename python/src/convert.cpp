#include "convert.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "pm/errors.hpp"

namespace pmpy {
namespace {

std::string type_name(py::handle v) {
  return py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>();
}

using NodePtr = std::unique_ptr<toml::node>;

// The dicts and lists being converted, outermost first: a container that contains itself is
// refused, and so is nesting deeper than any case needs (recursion would overflow the stack).
constexpr std::size_t kMaxNesting = 64;
thread_local std::vector<PyObject*> g_open_containers;

struct EnterContainer {
  EnterContainer(py::handle v, const std::string& where) {
    for (PyObject* open : g_open_containers)
      if (open == v.ptr())
        throw pm::CaseError(where + ": this " + type_name(v) +
                            " contains itself; a case is a tree of dicts and lists");
    if (g_open_containers.size() >= kMaxNesting)
      throw pm::CaseError(where + ": nested more than " + std::to_string(kMaxNesting) +
                          " dicts or lists deep; no case key is nested that deep");
    g_open_containers.push_back(v.ptr());
  }
  ~EnterContainer() { g_open_containers.pop_back(); }
  EnterContainer(const EnterContainer&) = delete;
  EnterContainer& operator=(const EnterContainer&) = delete;
};

bool is_dict(py::handle v) {
  return PyDict_Check(v.ptr()) != 0;
}

std::string key_of(py::handle k, const std::string& where) {
  if (!py::isinstance<py::str>(k))
    throw pm::CaseError(where + ": keys must be strings, got " + type_name(k) + " " +
                        py::repr(k).cast<std::string>());
  return k.cast<std::string>();
}

// One Python value as a TOML node (recursive through lists and dicts).
NodePtr make_node(py::handle v, const std::string& where) {
  // numpy scalars and arrays: as the Python values tolist() gives.
  if (py::hasattr(v, "dtype") && py::hasattr(v, "tolist")) {
    py::object plain = v.attr("tolist")();
    if (plain.ptr() != v.ptr())
      return make_node(plain, where);
  }
  if (PyBool_Check(v.ptr()))
    return std::make_unique<toml::value<bool>>(v.ptr() == Py_True);
  if (PyLong_Check(v.ptr())) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow != 0)
      throw pm::CaseError(where + ": integer " + py::repr(v).cast<std::string>() +
                          " does not fit a TOML integer (64 bits)");
    return std::make_unique<toml::value<std::int64_t>>(static_cast<std::int64_t>(x));
  }
  if (PyFloat_Check(v.ptr()))
    return std::make_unique<toml::value<double>>(PyFloat_AsDouble(v.ptr()));
  if (py::isinstance<py::str>(v))
    return std::make_unique<toml::value<std::string>>(v.cast<std::string>());
  if (is_dict(v))
    return std::make_unique<toml::table>(dict_to_table(v, where));
  if (PyList_Check(v.ptr()) || PyTuple_Check(v.ptr())) {
    const EnterContainer enter(v, where);
    auto a = std::make_unique<toml::array>();
    std::size_t k = 0;
    for (py::handle item : v)
      make_node(item, where + "[" + std::to_string(k++) + "]")->visit([&](auto&& n) {
        a->push_back(std::move(n));
      });
    return a;
  }
  if (v.is_none())
    throw pm::CaseError(where + ": None has no TOML form (leave the key out instead)");
  throw pm::CaseError(where + ": a value of Python type '" + type_name(v) +
                      "' has no TOML form (use numbers, strings, bools, lists and dicts)");
}

void assign(toml::table& t, const std::string& key, py::handle v, const std::string& where) {
  make_node(v, where)->visit([&](auto&& n) { t.insert_or_assign(key, std::move(n)); });
}

void merge(toml::table& t, py::handle dict, const std::string& where) {
  const EnterContainer enter(dict, where);
  for (auto [k, v] : py::reinterpret_borrow<py::dict>(dict)) {
    const std::string key = key_of(k, where);
    const std::string at = where + "." + key;
    if (v.is_none()) {
      t.erase(key);
    } else if (is_dict(v) && t.get(key) && t.get(key)->is_table()) {
      merge(*t.get(key)->as_table(), v, at);
    } else {
      assign(t, key, v, at);
    }
  }
}

// One step of an override path: a table key or an array index.
struct Token {
  bool is_index = false;
  std::string key;
  long long index = 0;
};

std::vector<Token> parse_path(const std::string& path, const std::string& where) {
  std::vector<Token> out;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) {
    throw pm::CaseError(where + ": " + why +
                        " (paths look like \"run.end_time\", \"bond[0].k\", "
                        "\"specimen.shape.hi[1]\")");
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos)
        bad("unclosed '['");
      const std::string num = path.substr(i + 1, close - i - 1);
      std::size_t used = 0;
      long long x = 0;
      try {
        x = std::stoll(num, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (num.empty() || used != num.size())
        bad("'" + num + "' is not an array index");
      out.push_back({true, {}, x});
      i = close + 1;
      if (i < path.size() && path[i] == '.')
        ++i;
    } else {
      std::size_t end = path.find_first_of(".[", i);
      if (end == std::string::npos)
        end = path.size();
      if (end == i)
        bad("empty key");
      out.push_back({false, path.substr(i, end - i), 0});
      i = end;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size())
          bad("path ends with '.'");
      }
    }
  }
  if (out.empty())
    bad("empty path");
  return out;
}

void apply_one(toml::table& root, const std::string& path, py::handle value) {
  const std::string where = "override '" + path + "'";
  const std::vector<Token> tokens = parse_path(path, where);
  toml::node* cur = &root;
  std::string walked;
  auto fail = [&](const std::string& why) { throw pm::CaseError(where + ": " + why); };
  auto index_in = [&](const toml::array& a, long long i, bool allow_append) -> std::size_t {
    const long long n = static_cast<long long>(a.size());
    const long long j = i < 0 ? i + n : i;
    if (j < 0 || j > n || (j == n && !allow_append))
      fail("index " + std::to_string(i) + " is outside '" + walked + "', which has " +
           std::to_string(n) + " element" + (n == 1 ? "" : "s"));
    return static_cast<std::size_t>(j);
  };
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const Token& t = tokens[k];
    const bool last = k + 1 == tokens.size();
    const std::string here = walked;
    if (!t.is_index) {
      walked += (walked.empty() ? "" : ".") + t.key;
      toml::table* tbl = cur->as_table();
      if (!tbl)
        fail("'" + here + "' is not a table, so it has no key '" + t.key + "'");
      if (last) {
        if (value.is_none())
          tbl->erase(t.key);
        else if (is_dict(value) && tbl->get(t.key) && tbl->get(t.key)->is_table())
          merge(*tbl->get(t.key)->as_table(), value, where);
        else
          assign(*tbl, t.key, value, where);
        return;
      }
      if (!tbl->get(t.key)) {
        if (tokens[k + 1].is_index)
          fail("the case has no array '" + walked + "' to index");
        tbl->insert_or_assign(t.key, toml::table{});
      }
      cur = tbl->get(t.key);
    } else {
      walked += "[" + std::to_string(t.index) + "]";
      toml::array* arr = cur->as_array();
      if (!arr)
        fail("'" + here + "' is not an array");
      const std::size_t i = index_in(*arr, t.index, true);
      if (last) {
        if (value.is_none()) {
          if (i < arr->size())
            arr->erase(arr->cbegin() + static_cast<std::ptrdiff_t>(i));
        } else if (i < arr->size() && is_dict(value) && arr->get(i)->is_table()) {
          merge(*arr->get(i)->as_table(), value, where);
        } else {
          NodePtr node = make_node(value, where);
          if (i < arr->size())
            arr->erase(arr->cbegin() + static_cast<std::ptrdiff_t>(i));
          node->visit([&](auto&& n) {
            arr->insert(arr->cbegin() + static_cast<std::ptrdiff_t>(i), std::move(n));
          });
        }
        return;
      }
      if (i == arr->size()) {
        if (tokens[k + 1].is_index)
          fail("cannot append a nested array at '" + walked + "'");
        arr->push_back(toml::table{}); // "bond[1].k" on a case with one bond adds a second
      }
      cur = arr->get(i);
    }
  }
}

py::object node_to_py(const toml::node& n) {
  if (const toml::table* t = n.as_table())
    return table_to_dict(*t);
  if (const toml::array* a = n.as_array()) {
    py::list l;
    for (const toml::node& e : *a)
      l.append(node_to_py(e));
    return std::move(l);
  }
  if (n.is_boolean())
    return py::bool_(*n.value<bool>());
  if (n.is_integer())
    return py::int_(*n.value<std::int64_t>());
  if (n.is_floating_point())
    return py::float_(*n.value<double>());
  if (n.is_string())
    return py::str(*n.value<std::string>());
  std::ostringstream s; // date, time, date-time
  n.visit([&](auto&& x) { s << x; });
  return py::str(s.str());
}

} // namespace

toml::table dict_to_table(py::handle dict, const std::string& where) {
  if (!is_dict(dict))
    throw pm::CaseError(where + ": expected a dict, got " + type_name(dict));
  const EnterContainer enter(dict, where.empty() ? "case" : where);
  toml::table t;
  for (auto [k, v] : py::reinterpret_borrow<py::dict>(dict)) {
    const std::string key = key_of(k, where);
    assign(t, key, v, where + (where.empty() ? "" : ".") + key);
  }
  return t;
}

py::dict table_to_dict(const toml::table& t) {
  py::dict d;
  for (auto&& [k, v] : t)
    d[py::str(std::string(k.str()))] = node_to_py(v);
  return d;
}

void apply_overrides(toml::table& root, py::handle overrides) {
  if (overrides.is_none())
    return;
  if (!is_dict(overrides))
    throw pm::CaseError("overrides: expected a dict of {\"path.to.key\": value}, got " +
                        type_name(overrides));
  for (auto [k, v] : py::reinterpret_borrow<py::dict>(overrides))
    apply_one(root, key_of(k, "overrides"), v);
}

py::array_t<double> soa_to_array(const std::array<std::vector<double>, 3>& c, int dim,
                                 std::size_t n) {
  py::array_t<double> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(dim)});
  auto w = a.mutable_unchecked<2>();
  for (int d = 0; d < dim; ++d)
    for (std::size_t i = 0; i < n; ++i)
      w(static_cast<py::ssize_t>(i), d) = c[d][i];
  return a;
}

} // namespace pmpy
