// Conversions between Python and the library: dicts <-> TOML tables (case files given in
// code), key overrides, and numpy arrays from the engine's structure-of-arrays storage.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>

namespace pmpy {

namespace py = pybind11;

// A dict (nested dicts, lists, tuples, numbers, strings, bools, numpy scalars and arrays) as a
// TOML table. `where` names the value in messages. Throws pm::CaseError for a value that has
// no TOML form (None, objects) or a non-string key.
toml::table dict_to_table(py::handle dict, const std::string& where);
// A TOML table as nested dicts and lists (dates and times as their TOML text).
py::dict table_to_dict(const toml::table& t);

// Applies overrides to a parsed case: each key is a path of table keys and array indices,
// "run.end_time", "bond[0].k", "specimen.shape.hi[1]"; a dict value merges into an existing
// table key by key (so {"run": {"end_time": 1e-5}} changes one key of [run]); any other value
// replaces; None removes the key. Missing tables on the path are created; an index past the
// end of an array throws pm::CaseError naming the override.
void apply_overrides(toml::table& root, py::handle overrides);

// (n, dim) float64 array (a copy) from SoA components.
py::array_t<double> soa_to_array(const std::array<std::vector<double>, 3>& c, int dim,
                                 std::size_t n);

template <class T> py::array_t<T> vector_to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

} // namespace pmpy
