#include "hybridnav/learning/env_registry.hpp"

#include <yaml-cpp/yaml.h>

#include "hybridnav/learning/pendulum.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::learning {

EnvironmentHandle makeEnvironment(const std::string& env_yaml,
                                  const std::filesystem::path& base_dir) {
  (void)base_dir;
  YAML::Node node;
  try {
    node = YAML::Load(env_yaml);
  } catch (const YAML::Exception& e) {
    throw world::InputError(std::string("env: malformed YAML: ") + e.what());
  }
  const std::string type = node["type"] ? node["type"].as<std::string>() : "";
  if (type == "pendulum") {
    EnvironmentHandle h;
    h.train = std::make_unique<PendulumEnv>();
    h.eval = std::make_unique<PendulumEnv>();
    h.spec_json = R"({"env":"pendulum","observation_dim":3,"action_dim":1})";
    return h;
  }
  throw world::InputError("env.type: unknown environment '" + type +
                          "' (valid: pendulum, navigation)");
}

}  // namespace hybridnav::learning
