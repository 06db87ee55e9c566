// Conversions between hybridnav values and Python objects shared by the binding files.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/scoring.hpp"

namespace hybridnav::python {

namespace py = pybind11;

/// \brief A float64 array of shape (n, 3) [x, y, theta] from poses (one copy).
py::array_t<double> posesToArray(const std::vector<world::Pose2D>& poses);

/// \brief A pose from a sequence (x, y) or (x, y, theta); InputError naming `what` otherwise.
world::Pose2D poseFrom(const py::handle& value, const std::string& what);

/// \brief A pose as the tuple (x, y, theta).
py::tuple poseTuple(const world::Pose2D& pose);

/// \brief Trajectory samples from a float array of shape (n, 3) [t, x, y] or (n, 4)
/// [t, x, y, theta]; InputError naming `what` on another shape.
std::vector<world::TimedPose> trajectoryFrom(const py::array_t<double, py::array::forcecast>& a,
                                             const std::string& what);

/// \brief A float64 array (n, 4) [t, x, y, theta] of trajectory samples.
py::array_t<double> trajectoryToArray(const std::vector<world::TimedPose>& trajectory);

/// \brief A float32 array over a copy of `values` (shape (n,)).
py::array_t<float> floatArray(const std::vector<float>& values);

/// \brief json.loads(text): Python objects from a JSON text the library wrote.
py::object fromJson(const std::string& text);

void bindWorld(py::module_& m);
void bindPlanning(py::module_& m);
void bindEnv(py::module_& m);
void bindPolicy(py::module_& m);

}  // namespace hybridnav::python
