// The `pdrnav` Python module: the framework's replay, streaming core, scoring, simulator and
// IGRF-14 for notebooks and scripts (docs/python.md).
#include "bindings.hpp"

#include "pdrnav/common/error.hpp"
#include "pdrnav/version.hpp"

namespace pdrnav::python {

namespace {
// Set by register_errors(); the translator raises them.
PyObject* g_input_error = nullptr;
PyObject* g_config_error = nullptr;

// A Python exception of `type` with the framework's one-line message ("FILE:LINE: what") and,
// for input errors, .file and .line, so a script can point at the row without parsing.
void raise(PyObject* type, const char* what, const InputError* input = nullptr) {
  py::object e = py::reinterpret_borrow<py::object>(type)(what);
  if (input) {
    e.attr("file") = input->file();
    e.attr("line") = input->line();
  }
  PyErr_SetObject(type, e.ptr());
}
}  // namespace

void register_errors(py::module_& m) {
  // ValueError: a bad file or config is a bad argument value, as for json or csv.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  g_input_error = input_error.ptr();
  g_config_error = config_error.ptr();
  input_error.doc() = "Bad content in a data file (IMU log, track, ground truth): 'FILE:LINE: what'; .file, .line.";
  config_error.doc() = "A configuration value missing, unknown or out of range: 'FILE:LINE: key.path: what'.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise(g_input_error, e.what(), &e);
    } catch (const ConfigError& e) {
      raise(g_config_error, e.what());
    }
  });
}

std::string fspath(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

}  // namespace pdrnav::python

PYBIND11_MODULE(pdrnav, m) {
  m.doc() =
      "Foot-mounted pedestrian dead reckoning: replay a log (run), stream samples (Core), score "
      "against ground-control points (evaluate_gcp), simulate walks (simulate), IGRF-14 (igrf). "
      "See docs/python.md.";
  m.attr("__version__") = pdrnav::kVersion;
  pdrnav::python::register_errors(m);
  pdrnav::python::register_navigation(m);
  pdrnav::python::register_tools(m);
}
