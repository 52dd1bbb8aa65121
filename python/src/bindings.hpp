#pragma once
// Shared by the module's source files: each registers its part of `pdrnav` on the module.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "pdrnav/geo/local_geodetic_frame.hpp"
#include "pdrnav/track/track_point.hpp"

namespace pdrnav::python {

namespace py = pybind11;

void register_errors(py::module_& m);
void register_navigation(py::module_& m);  // run, Core, read_imu, Result, Footfall
void register_tools(py::module_& m);       // evaluate_gcp, simulate, igrf

// The track as a dict of NumPy arrays, one entry per footfall (names: docs/python.md).
py::dict track_arrays(const std::vector<TrackPoint>& points, const std::optional<geo::GeodeticPoint>& origin);

// os.fspath() of a str or path-like argument.
std::string fspath(const py::handle& path);

}  // namespace pdrnav::python
