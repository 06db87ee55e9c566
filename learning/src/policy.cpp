// Policy files: the actor, its architecture, spec and training config in safetensors.
#include "hybridnav/learning/policy.hpp"

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/json.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "hybridnav/world/data_files.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

constexpr const char* kActor = "actor";

void requireJson(const std::string& json, const std::string& what, bool object) {
  const nn::JsonValue v = nn::JsonValue::parse(json, what);
  if (object && !v.isObject()) throw InputError(what + " must be a JSON object, got " + v.dump());
}

}  // namespace

void savePolicy(const std::filesystem::path& path, const nn::Mlp& actor,
                const std::string& spec_json, const std::string& config_json,
                const std::string& waypoints_json) {
  requireJson(spec_json, "policy spec", true);
  const std::string config = config_json.empty() ? "{}" : config_json;
  requireJson(config, "policy config", false);
  nn::SafeTensors st;
  nn::addNetwork(st, kActor, actor);
  st.setMetadata("format", "pt");
  st.setMetadata("kind", "policy");
  st.setMetadata("architecture", nn::architectureJson(actor));
  st.setMetadata("spec", spec_json);
  st.setMetadata("config", config);
  if (!waypoints_json.empty()) {
    requireJson(waypoints_json, "policy waypoints", true);
    st.setMetadata("waypoints", waypoints_json);
  }
  st.save(path);
}

std::optional<std::pair<double, double>> LoadedPolicy::waypoints() const {
  const auto it = metadata.find("waypoints");
  if (it == metadata.end()) return std::nullopt;
  const nn::JsonValue v = nn::JsonValue::parse(it->second, source + ": metadata 'waypoints'");
  const nn::JsonValue* spacing = v.find("spacing");
  const nn::JsonValue* radius = v.find("switch_radius");
  if (!spacing || !radius || !spacing->isNumber() || !radius->isNumber() ||
      !(spacing->asDouble() > 0.0) || !(radius->asDouble() >= 0.0))
    throw InputError(source +
                     ": metadata 'waypoints' needs a positive spacing and a "
                     "non-negative switch_radius, got " +
                     it->second);
  return std::pair{spacing->asDouble(), radius->asDouble()};
}

std::string LoadedPolicy::algorithm() const {
  if (config_json.empty()) return "";
  const nn::JsonValue c = nn::JsonValue::parse(config_json, source + ": metadata 'config'");
  if (!c.isObject()) return "";
  if (const nn::JsonValue* a = c.find("algorithm"); a && a->isString()) {
    const std::string name = a->asString();
    return name == "td3" || name == "ppo" || name == "appo" ? name : "";
  }
  // TD3 runs wrote their td3: block without an algorithm: field.
  return c.find("td3") ? "td3" : "";
}

void savePolicy(const std::filesystem::path& path, const Td3Agent& agent,
                const std::string& spec_json, const std::string& config_json) {
  savePolicy(path, agent.actor(), spec_json, config_json);
}

LoadedPolicy loadPolicy(const std::filesystem::path& given) {
  const std::filesystem::path path = world::findDataFile(given);
  const nn::SafeTensors st = nn::SafeTensors::load(path);
  const std::string where = path.string();
  const auto kind = st.metadataValue("kind");
  if (kind != "policy" && kind != "checkpoint")
    throw InputError(where + ": not a hybridnav policy (metadata 'kind' is " +
                     (kind ? core::quote(*kind) : std::string("absent")) +
                     ", expected 'policy' or 'checkpoint')");
  LoadedPolicy p;
  p.source = where;
  p.metadata = st.metadata();
  p.spec_json = st.requireMetadata("spec");
  p.config_json = st.requireMetadata("config");
  requireJson(p.spec_json, where + ": metadata 'spec'", true);
  requireJson(p.config_json, where + ": metadata 'config'", false);
  p.actor = nn::networkFromArchitecture(st.requireMetadata("architecture"),
                                        where + ": metadata 'architecture'");
  nn::readNetwork(st, kActor, p.actor);
  if (*kind == "policy") {
    const std::size_t expected = p.actor.tensors().size();
    if (st.tensors().size() != expected)
      for (const nn::TensorData& t : st.tensors()) {
        bool known = false;
        for (const auto& a : p.actor.tensors()) known = known || t.name == kActor + ("." + a.name);
        if (!known)
          throw InputError(where + ": unexpected tensor '" + t.name +
                           "' (not part of the recorded architecture)");
      }
  }
  return p;
}

void requireSpec(const LoadedPolicy& policy, const std::string& expected_spec_json) {
  const nn::JsonValue have =
      nn::JsonValue::parse(policy.spec_json, policy.source + ": policy spec");
  const nn::JsonValue want = nn::JsonValue::parse(expected_spec_json, "expected spec");
  if (const auto d = nn::firstDifference(have, want))
    throw InputError(policy.source + ": policy does not fit this environment: spec field '" +
                     (d->path.empty() ? std::string("(whole spec)") : d->path) + "' is " + d->here +
                     " in the policy, " + d->there + " in the environment");
}

}  // namespace hybridnav::learning
