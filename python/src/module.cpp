// The compiled part of `import pmfrag` (doc/python.md): the error hierarchy, threads, and the
// bindings of cases, plans, the bridge and run files (bind_*.cpp).
#include <new>
#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "pm/build_info.hpp"
#include "pm/errors.hpp"
#include "pm/run/threads.hpp"

namespace py = pybind11;

namespace {

// Python exception types, created once with the module and kept for the interpreter's life.
struct ErrorTypes {
  PyObject* base = nullptr;
  PyObject* usage = nullptr;
  PyObject* case_ = nullptr;
  PyObject* model = nullptr;
  PyObject* unstable = nullptr;
  PyObject* output = nullptr;
  PyObject* resources = nullptr;
};
ErrorTypes errors;

PyObject* add_error(py::module_& m, const char* name, PyObject* base, int exit_code,
                    const char* doc) {
  const std::string qualified = std::string("pmfrag.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type)
    throw py::error_already_set();
  PyObject_SetAttrString(type, "exit_code", py::int_(exit_code).ptr());
  m.attr(name) = py::handle(type); // the module holds a reference; `type` keeps ours
  return type;
}

void register_errors(py::module_& m) {
  errors.base = add_error(m, "Error", PyExc_RuntimeError, pm::kExitInternal,
                          "Base of every pmfrag error (pm::Error); exit_code is the CLI's code.");
  errors.usage = add_error(m, "UsageError", errors.base, pm::kExitUsage,
                           "A call was made with bad arguments (pm::UsageError).");
  errors.case_ =
      add_error(m, "CaseError", errors.base, pm::kExitCase,
                "A case is wrong: 'file:line:column: [table] key: ...' (pm::CaseError).");
  errors.model = add_error(m, "ModelError", errors.base, pm::kExitCase,
                           "The case describes a model that cannot be built or run, or the "
                           "bridge cannot meet a target (pm::ModelError).");
  errors.unstable = add_error(m, "InstabilityError", errors.base, pm::kExitUnstable,
                              "The integration went unstable (pm::InstabilityError).");
  errors.output = add_error(m, "OutputError", errors.base, pm::kExitIo,
                            "A file could not be read or written (pm::OutputError).");
  errors.resources = add_error(m, "ResourceError", errors.base, pm::kExitResources,
                               "Not enough memory for what the case asks (pm::ResourceError).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p)
        std::rethrow_exception(p);
    } catch (const pm::UsageError& e) {
      PyErr_SetString(errors.usage, e.what());
    } catch (const pm::CaseError& e) {
      PyErr_SetString(errors.case_, e.what());
    } catch (const pm::ModelError& e) {
      PyErr_SetString(errors.model, e.what());
    } catch (const pm::InstabilityError& e) {
      PyErr_SetString(errors.unstable, e.what());
    } catch (const pm::OutputError& e) {
      PyErr_SetString(errors.output, e.what());
    } catch (const pm::ResourceError& e) {
      PyErr_SetString(errors.resources, e.what());
    } catch (const pm::Error& e) {
      PyErr_SetString(errors.base, e.what());
    } catch (const std::bad_alloc&) {
      PyErr_SetString(errors.resources, "not enough memory for this case (Plan.memory_bytes is "
                                        "the estimate of what the run needs)");
    }
  });
}

} // namespace

PYBIND11_MODULE(_pmfrag, m) {
  m.doc() = "pmfrag: particle modelling of dynamic fragmentation (doc/python.md)";
  register_errors(m);

  m.attr("__version__") = pm::kPmfragVersion;
  m.attr("SPIN_COUNT") = pm::kSpinCount;
  m.def("build_info", &pm::build_info, "Compiler, flags and revision of the library.");
  m.def(
      "set_threads",
      [](int n) {
        if (n < 1)
          throw pm::UsageError("set_threads expects a positive integer, got " + std::to_string(n));
        pm::set_thread_count(n);
      },
      py::arg("n"),
      "Sets the OpenMP threads of later runs and steps (results are bitwise the same for every "
      "count). Applies to the calling thread, as OpenMP's omp_set_num_threads.");
  m.def("threads", &pm::thread_count, "The OpenMP thread count runs and steps use.");

  // For the tests of the translation table: throws the named C++ exception.
  m.def("_raise_for_test", [](const std::string& kind, const std::string& message) {
    if (kind == "usage")
      throw pm::UsageError(message);
    if (kind == "case")
      throw pm::CaseError(message);
    if (kind == "model")
      throw pm::ModelError(message);
    if (kind == "unstable")
      throw pm::InstabilityError(message);
    if (kind == "output")
      throw pm::OutputError(message);
    if (kind == "resources")
      throw pm::ResourceError(message);
    if (kind == "bad_alloc")
      throw std::bad_alloc();
    throw std::logic_error(message);
  });

  pmpy::bind_case(m);
  pmpy::bind_bridge(m);
  pmpy::bind_run_file(m);
}
