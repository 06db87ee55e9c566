// Bindings of the navigation environment with the Gymnasium API: NavEnv (one) and VecNavEnv
// (n stepped in C++ without the GIL, auto-reset as Gymnasium's vector API), and the C++
// evaluator.
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "convert.hpp"
#include "env_core.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/evaluation.hpp"
#include "hybridnav/world/simulator.hpp"

namespace hybridnav::python {
namespace {

using namespace pybind11::literals;
using core::InputError;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

/// The env: block of a config file path or a dict (a training config with an `env` key, or the
/// env: block itself; relative paths against base_dir, default the working folder).
EnvSource envSource(const py::object& config, const py::object& base_dir) {
  py::module_ os = py::module_::import("os");
  if (py::isinstance<py::dict>(config)) {
    py::dict d = config.cast<py::dict>();
    py::object full = d.contains("env") ? py::object(d) : py::object(py::dict(py::arg("env") = d));
    const std::string text = py::module_::import("json").attr("dumps")(full).cast<std::string>();
    const std::string base = base_dir.is_none() ? os.attr("getcwd")().cast<std::string>()
                                                : os.attr("fspath")(base_dir).cast<std::string>();
    return envSourceFromText(text, base, "config dict");
  }
  try {
    return envSourceFromFile(os.attr("fspath")(config).cast<std::string>());
  } catch (const py::error_already_set&) {
    throw InputError("NavEnv: config must be a training config file path or a dict");
  }
}

py::array_t<float> vectorArray(const Eigen::VectorXf& v) {
  return py::array_t<float>(v.size(), v.data());
}

py::array_t<float> boundsArray(const Eigen::VectorXf& v) {
  return vectorArray(v);
}

py::dict stepInfo(const learning::StepResult& r) {
  py::dict info;
  info["success"] = r.success;
  info["collision"] = r.collision;
  return info;
}

py::dict finalInfo(const EpisodeStep& s, std::uint64_t seed) {
  py::dict info = stepInfo(s.result);
  info["episode"] = py::dict(py::arg("r") = s.episode_return, py::arg("l") = s.episode_length);
  info["seed"] = seed;
  return info;
}

void requireFinite(const float* a, py::ssize_t n, const char* what) {
  for (py::ssize_t k = 0; k < n; ++k)
    if (!std::isfinite(a[k]))
      throw InputError(std::string(what) + ": action " + std::to_string(k) + " is not finite");
}

/// One NavEnv (EnvCore) with its config, for the binding.
struct PyNavEnv {
  PyNavEnv(const py::object& config, std::uint64_t seed, bool eval, const py::object& base_dir)
      : nav(navConfig(envSource(config, base_dir), eval)), core(nav, seed, 1), held_out(eval) {}
  learning::NavEnvConfig nav;
  EnvCore core;
  bool held_out;
};

py::tuple resetEnv(PyNavEnv& e, std::optional<std::uint64_t> seed, const py::object& options) {
  if (!options.is_none()) {
    for (auto item : options.cast<py::dict>()) {
      const std::string key = py::str(item.first);
      if (key != "task")
        throw InputError("NavEnv.reset: unknown option " + core::quote(key) + " (valid: task)");
      e.core.env().selectTask(item.second.cast<int>());
    }
  }
  const Eigen::VectorXf* obs = nullptr;
  {
    py::gil_scoped_release release;
    obs = &e.core.reset(seed);
  }
  py::dict info;
  info["seed"] = e.core.episodeSeed();
  info["stage"] = e.core.env().stage();
  info["corrupted"] = e.core.env().corrupted();
  info["task"] = e.core.env().currentTask();
  return py::make_tuple(vectorArray(*obs), info);
}

py::tuple stepEnv(PyNavEnv& e, const FloatArray& action) {
  if (action.size() != 2 || action.ndim() > 1)
    throw InputError("NavEnv.step: the action must have shape (2,) (v, w in [-1, 1])");
  requireFinite(action.data(), 2, "NavEnv.step");
  const Eigen::Map<const Eigen::VectorXf> a(action.data(), 2);
  EpisodeStep s;
  {
    py::gil_scoped_release release;
    s = e.core.step(a);
  }
  py::dict info = stepInfo(s.result);
  if (s.result.terminated || s.result.truncated)
    info["episode"] = py::dict(py::arg("r") = s.episode_return, py::arg("l") = s.episode_length);
  return py::make_tuple(vectorArray(s.result.obs), s.result.reward, s.result.terminated,
                        s.result.truncated, info);
}

struct PyVecNavEnv {
  PyVecNavEnv(int n, const py::object& config, std::uint64_t seed, bool eval,
              const py::object& base_dir, int threads)
      : nav(navConfig(envSource(config, base_dir), eval)) {
    py::gil_scoped_release release;
    core = std::make_unique<VecCore>(nav, n, seed, threads);
  }
  learning::NavEnvConfig nav;
  std::unique_ptr<VecCore> core;
};

py::tuple resetVec(PyVecNavEnv& v, std::optional<std::uint64_t> seed, const py::object& options) {
  if (!options.is_none() && !options.cast<py::dict>().empty())
    throw InputError("VecNavEnv.reset: no options are supported");
  const int n = v.core->size(), dim = v.core->observationDim();
  py::array_t<float> obs({n, dim});
  float* out = obs.mutable_data();
  {
    py::gil_scoped_release release;
    v.core->reset(seed, out);
  }
  py::array_t<std::uint64_t> seeds(n);
  for (int i = 0; i < n; ++i) seeds.mutable_at(i) = v.core->env(i).episodeSeed();
  py::dict info;
  info["seed"] = seeds;
  return py::make_tuple(obs, info);
}

py::tuple stepVec(PyVecNavEnv& v, const FloatArray& actions) {
  const int n = v.core->size(), dim = v.core->observationDim();
  if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != 2)
    throw InputError("VecNavEnv.step: actions must have shape (" + std::to_string(n) + ", 2)");
  requireFinite(actions.data(), 2 * n, "VecNavEnv.step");
  py::array_t<float> obs({n, dim});
  float* out = obs.mutable_data();
  std::vector<float> final_obs;
  VecStep s;
  {
    py::gil_scoped_release release;
    s = v.core->step(actions.data(), out, final_obs);
  }
  py::array_t<double> rewards(n, s.rewards.data());
  py::array_t<bool> terminated(n), truncated(n);
  for (int i = 0; i < n; ++i) {
    terminated.mutable_at(i) = s.terminated[static_cast<std::size_t>(i)] != 0;
    truncated.mutable_at(i) = s.truncated[static_cast<std::size_t>(i)] != 0;
  }
  py::dict info;
  if (!s.ended.empty()) {
    py::module_ np = py::module_::import("numpy");
    py::object final_observation = np.attr("full")(n, py::none(), "dtype"_a = "object");
    py::object final_info = np.attr("full")(n, py::none(), "dtype"_a = "object");
    py::array_t<bool> mask(n);
    std::fill(mask.mutable_data(), mask.mutable_data() + n, false);
    for (std::size_t k = 0; k < s.ended.size(); ++k) {
      const int i = s.ended[k];
      final_observation[py::int_(i)] =
          py::array_t<float>(dim, final_obs.data() + static_cast<std::ptrdiff_t>(k) * dim);
      final_info[py::int_(i)] = finalInfo(s.final_steps[k], s.final_seeds[k]);
      mask.mutable_at(i) = true;
    }
    info["final_observation"] = final_observation;
    info["_final_observation"] = mask;
    info["final_info"] = final_info;
    info["_final_info"] = np.attr("array")(mask, "copy"_a = true);
  }
  return py::make_tuple(obs, rewards, terminated, truncated, info);
}

py::dict evaluationDict(const learning::Evaluation& e) {
  py::dict d;
  d["episodes"] = e.episodes;
  d["mean_return"] = e.mean_return;
  d["std_return"] = e.std_return;
  d["success_rate"] = e.success_rate;
  d["collision_rate"] = e.collision_rate;
  d["timeout_rate"] = e.timeout_rate;
  d["mean_length"] = e.mean_length;
  d["returns"] = e.returns;
  return d;
}

}  // namespace

/// The running environment; std::logic_error before the first reset (NavEnv has no episode).
const learning::NavEnv& started(const PyNavEnv& e) {
  if (!e.core.started()) throw std::logic_error("NavEnv: no episode yet; call reset() first");
  return e.core.env();
}

void bindEnv(py::module_& m) {
  py::class_<PyNavEnv>(m, "NavEnv",
                       "The navigation environment (C++ NavEnv) with the Gymnasium API. "
                       "reset(seed=s) runs the C++ reset(s); reset() takes the next seed "
                       "(s + 1, s + 2, ...).")
      .def(py::init<const py::object&, std::uint64_t, bool, const py::object&>(), py::arg("config"),
           py::arg("seed") = 0, py::arg("eval") = false, py::arg("base_dir") = py::none(),
           "config: a training config file (its env: block) or a dict (a whole config, or the "
           "env: block); eval: the held-out evaluation copy that `hybridnav eval` uses.")
      .def("reset", &resetEnv, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none(),
           "Starts an episode -> (obs, info). options: {'task': i} holds the Tasks mode to "
           "task i (-1: a draw per episode).")
      .def("step", &stepEnv, py::arg("action"),
           "Applies an action (2,) in [-1, 1] -> (obs, reward, terminated, truncated, info).")
      .def_property_readonly("observation_dim",
                             [](const PyNavEnv& e) { return e.core.env().observationDim(); })
      .def_property_readonly("observation_bounds",
                             [](const PyNavEnv& e) {
                               const auto [lo, hi] = observationBounds(e.nav.spec);
                               return py::make_tuple(boundsArray(lo), boundsArray(hi));
                             })
      .def_property_readonly(
          "spec_json", [](const PyNavEnv& e) { return e.nav.spec.toJson(); },
          "The observation/action spec as policy files store it.")
      .def_property_readonly("max_steps", [](const PyNavEnv& e) { return e.nav.max_steps; })
      .def_property_readonly("held_out", [](const PyNavEnv& e) { return e.held_out; })
      .def_property_readonly("stage", [](const PyNavEnv& e) { return e.core.env().stage(); })
      .def_property_readonly("pose", [](const PyNavEnv& e) { return poseTuple(started(e).pose()); })
      .def_property_readonly("goal", [](const PyNavEnv& e) { return poseTuple(started(e).goal()); })
      .def_property_readonly("waypoints",
                             [](const PyNavEnv& e) { return posesToArray(started(e).waypoints()); })
      .def_property_readonly(
          "scene", [](const PyNavEnv& e) { return started(e).simulator().scene(); },
          "The current episode's scene (a copy).");

  py::class_<PyVecNavEnv>(m, "VecNavEnv",
                          "n navigation environments stepped together in C++ with the GIL "
                          "released; auto-reset as Gymnasium's vector API (final_observation, "
                          "final_info and their masks in info). Environment i starts from "
                          "seed + i and takes seeds seed + i + k n after.")
      .def(py::init<int, const py::object&, std::uint64_t, bool, const py::object&, int>(),
           py::arg("n"), py::arg("config"), py::arg("seed") = 0, py::arg("eval") = false,
           py::arg("base_dir") = py::none(), py::arg("threads") = 1)
      .def("reset", &resetVec, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none(), "Resets every environment -> (obs (n, dim), info).")
      .def("step", &stepVec, py::arg("actions"),
           "Steps every environment with actions (n, 2) -> (obs, rewards, terminated, "
           "truncated, info), arrays of n.")
      .def_property_readonly("num_envs", [](const PyVecNavEnv& v) { return v.core->size(); })
      .def_property_readonly("observation_dim",
                             [](const PyVecNavEnv& v) { return v.core->observationDim(); })
      .def_property_readonly("observation_bounds",
                             [](const PyVecNavEnv& v) {
                               const auto [lo, hi] = observationBounds(v.nav.spec);
                               return py::make_tuple(boundsArray(lo), boundsArray(hi));
                             })
      .def_property_readonly("spec_json", [](const PyVecNavEnv& v) { return v.nav.spec.toJson(); })
      .def_property_readonly("max_steps", [](const PyVecNavEnv& v) { return v.nav.max_steps; });

  m.def(
      "evaluate",
      [](learning::LoadedPolicy& policy, PyNavEnv& env, int episodes, std::uint64_t seed) {
        if (episodes < 1 || episodes > learning::kMaxEvalEpisodes)
          throw InputError("evaluate: episodes must be in [1, " +
                           std::to_string(learning::kMaxEvalEpisodes) + "], got " +
                           std::to_string(episodes));
        learning::requireSpec(policy, env.nav.spec.toJson());
        env.core.invalidate();
        learning::Evaluation e;
        {
          py::gil_scoped_release release;
          e = learning::evaluate(policy.actor, env.core.env(), episodes, seed);
        }
        return evaluationDict(e);
      },
      py::arg("policy"), py::arg("env"), py::arg("episodes") = 100,
      py::arg("seed") = learning::kFirstHeldOutSeed,
      "The C++ evaluator (`hybridnav eval`): `episodes` deterministic episodes, episode e from "
      "reset(seed + e) -> {'success_rate', 'mean_return', ...}. Use an eval=True NavEnv for "
      "the held-out figures.");
  m.attr("FIRST_HELD_OUT_SEED") = learning::kFirstHeldOutSeed;
}

}  // namespace hybridnav::python
