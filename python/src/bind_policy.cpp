// Bindings of policy files: load_policy(path) gives a callable actor (numpy in, numpy out).
#include <pybind11/stl.h>

#include <string>

#include "convert.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/policy.hpp"

namespace hybridnav::python {
namespace {

using core::InputError;

/// Actions for one observation (dim,) or a batch (batch, dim): the C-ordered batch is the
/// column-major (dim, batch) matrix the network reads, so no copy is made on the way in.
py::array_t<float> act(learning::LoadedPolicy& policy,
                       const py::array_t<float, py::array::c_style | py::array::forcecast>& obs) {
  nn::Mlp& actor = policy.actor;
  const int dim = actor.inputDim();
  if (obs.ndim() < 1 || obs.ndim() > 2 || obs.shape(obs.ndim() - 1) != dim)
    throw InputError(policy.source + ": the policy takes observations of shape (" +
                     std::to_string(dim) + ",) or (batch, " + std::to_string(dim) + ")");
  const py::ssize_t batch = obs.ndim() == 2 ? obs.shape(0) : 1;
  if (batch < 1) throw InputError(policy.source + ": an empty batch of observations");
  const Eigen::Map<const nn::Mlp::Matrix> x(obs.data(), dim, batch);
  if (!x.allFinite()) throw InputError(policy.source + ": an observation is not finite");
  const nn::Mlp::Matrix& y = actor.forward(x);
  const py::ssize_t out_dim = actor.outputDim();
  py::array_t<float> out =
      obs.ndim() == 2 ? py::array_t<float>({batch, out_dim}) : py::array_t<float>(out_dim);
  std::copy(y.data(), y.data() + y.size(), out.mutable_data());  // (out_dim, batch) col-major
  return out;
}

}  // namespace

void bindPolicy(py::module_& m) {
  py::class_<learning::LoadedPolicy>(m, "Policy",
                                     "A trained actor from a policy file: call it on an "
                                     "observation (dim,) or a batch (batch, dim) of float32 for "
                                     "the deterministic action(s) in [-1, 1].")
      .def("__call__", &act, py::arg("obs"))
      .def_property_readonly("input_dim",
                             [](const learning::LoadedPolicy& p) { return p.actor.inputDim(); })
      .def_property_readonly("output_dim",
                             [](const learning::LoadedPolicy& p) { return p.actor.outputDim(); })
      .def_property_readonly(
          "spec", [](const learning::LoadedPolicy& p) { return fromJson(p.spec_json); },
          "The observation/action spec it was trained with.")
      .def_property_readonly(
          "config",
          [](const learning::LoadedPolicy& p) {
            return fromJson(p.config_json.empty() ? "{}" : p.config_json);
          },
          "The training config it was trained with.")
      .def_readonly("metadata", &learning::LoadedPolicy::metadata,
                    "The file's whole safetensors __metadata__ (str -> str).")
      .def_readonly("source", &learning::LoadedPolicy::source)
      .def_property_readonly(
          "waypoints", &learning::LoadedPolicy::waypoints,
          "(spacing, switch_radius) of the waypoint handoff it was trained with, or None.")
      .def("__repr__", [](const learning::LoadedPolicy& p) {
        return "<hybridnav.Policy " + p.source + ": " + std::to_string(p.actor.inputDim()) +
               " -> " + std::to_string(p.actor.outputDim()) + ">";
      });
  m.def(
      "load_policy", [](const std::string& path) { return learning::loadPolicy(path); },
      py::arg("path"), "Reads a policy file (safetensors) or the actor of a training checkpoint.");
}

}  // namespace hybridnav::python
