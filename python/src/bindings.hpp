// Shared declarations of the binding files: the Python-side Case object and helpers that more
// than one binding uses.
#pragma once

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>

#include "pm/case/case_file.hpp"
#include "pm/fracture.hpp"

namespace pmpy {

namespace py = pybind11;

// A loaded case: the resolved CaseFile (bond targets calibrated) and the table it came from.
struct Case {
  pm::CaseFile file;
  toml::table table; // the input as read (after overrides), for to_dict()
};

// Break events as a dict of numpy columns, the layout of the run file's /breaks.
py::dict break_events_to_dict(const std::vector<pm::BreakEvent>& events);

void bind_case(py::module_& m);
void bind_bridge(py::module_& m);
void bind_run_file(py::module_& m);

} // namespace pmpy
