// The `hybridnav._core` extension: one exception type and the bindings of each area.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "convert.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::python {

py::array_t<double> posesToArray(const std::vector<world::Pose2D>& poses) {
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{3}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto r = static_cast<py::ssize_t>(k);
    v(r, 0) = poses[k].x;
    v(r, 1) = poses[k].y;
    v(r, 2) = poses[k].theta;
  }
  return out;
}

world::Pose2D poseFrom(const py::handle& value, const std::string& what) {
  std::vector<double> v;
  try {
    v = value.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw core::InputError(what + ": expected a sequence (x, y) or (x, y, theta) of numbers");
  }
  if (v.size() != 2 && v.size() != 3)
    throw core::InputError(what + ": expected 2 or 3 numbers (x, y[, theta]), got " +
                           std::to_string(v.size()));
  const world::Pose2D p{v[0], v[1], v.size() == 3 ? world::wrapAngle(v[2]) : 0.0};
  if (!world::isFinite(p)) throw core::InputError(what + ": every coordinate must be finite");
  return p;
}

py::tuple poseTuple(const world::Pose2D& pose) {
  return py::make_tuple(pose.x, pose.y, pose.theta);
}

std::vector<world::TimedPose> trajectoryFrom(const py::array_t<double, py::array::forcecast>& a,
                                             const std::string& what) {
  if (a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 4))
    throw core::InputError(what +
                           ": expected an array of shape (n, 3) [t, x, y] or (n, 4) "
                           "[t, x, y, theta]");
  const auto v = a.unchecked<2>();
  std::vector<world::TimedPose> out(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t k = 0; k < a.shape(0); ++k)
    out[static_cast<std::size_t>(k)] = {v(k, 0),
                                        {v(k, 1), v(k, 2), a.shape(1) == 4 ? v(k, 3) : 0.0}};
  return out;
}

py::array_t<double> trajectoryToArray(const std::vector<world::TimedPose>& trajectory) {
  py::array_t<double> out({static_cast<py::ssize_t>(trajectory.size()), py::ssize_t{4}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const auto r = static_cast<py::ssize_t>(k);
    v(r, 0) = trajectory[k].t;
    v(r, 1) = trajectory[k].pose.x;
    v(r, 2) = trajectory[k].pose.y;
    v(r, 3) = trajectory[k].pose.theta;
  }
  return out;
}

py::array_t<float> floatArray(const std::vector<float>& values) {
  return py::array_t<float>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::object fromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace hybridnav::python

PYBIND11_MODULE(_core, m) {
  namespace hp = hybridnav::python;
  namespace py = pybind11;
  m.doc() =
      "hybridnav's C++ core: the navigation environment (NavEnv, VecNavEnv), scenes and map "
      "loaders, the simulator, LiDAR and its corruption, global planners, FCL scoring, "
      "policies and the navigator. Import the package `hybridnav`, not this module.";
  m.attr("__version__") = HYBRIDNAV_VERSION;
  m.attr("SOURCE_DATA_DIR") = HYBRIDNAV_SOURCE_DATA_DIR;
  // Bad input (a file, field or value) raises InputError, a ValueError, with the one-line
  // message the command line prints after "hybridnav <command>: ".
  static py::exception<hybridnav::core::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hybridnav::core::InputError& e) {
      input_error(hybridnav::core::escaped(e.what()).c_str());
    }
  });
  hp::bindWorld(m);
  hp::bindPlanning(m);
  hp::bindPolicy(m);
  hp::bindEnv(m);
}
