// Training config YAML (the only place that parses it) and its JSON form.
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/learning/training/train_loop.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/algorithms/budget.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/nn/json.hpp"
#include "hybridnav/world/data_files.hpp"
#include "hybridnav/world/numbers.hpp"
#include "hybridnav/world/yaml_keys.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

/// Reads scalars and sequences of one config file, naming the file and field in errors.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(source_ + ": field '" + field + "' " + what);
  }

  std::string scalar(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "must be a single value");
    return n.Scalar();
  }

  std::int64_t integer(const YAML::Node& n, const std::string& field) const {
    const std::string s = scalar(n, field);
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(field, "must be an integer, got " + core::quote(s));
    return v;
  }

  int integer32(const YAML::Node& n, const std::string& field) const {
    const std::int64_t v = integer(n, field);
    if (v < -2'000'000'000 || v > 2'000'000'000)
      fail(field, "is out of range: " + core::quote(n.Scalar()));
    return static_cast<int>(v);
  }

  std::uint64_t unsignedInteger(const YAML::Node& n, const std::string& field) const {
    const std::string s = scalar(n, field);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(field, "must be a non-negative integer, got " + core::quote(s));
    return v;
  }

  double number(const YAML::Node& n, const std::string& field) const {
    const std::string s = scalar(n, field);
    const std::optional<double> v = world::parseDecimal(s);
    if (!v) fail(field, "must be a finite decimal number, got " + core::quote(s));
    return *v;
  }

  std::vector<int> widths(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence()) fail(field, "must be a list of layer widths, e.g. [400, 300]");
    std::vector<int> out;
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(integer32(n[i], field + "[" + std::to_string(i) + "]"));
    return out;
  }

  std::filesystem::path path(const YAML::Node& n, const std::string& field,
                             const std::filesystem::path& base_dir) const {
    const std::filesystem::path p = scalar(n, field);
    return p.is_relative() ? base_dir / p : p;
  }

  using Setter = std::function<void(const YAML::Node&, const std::string&)>;

  /// Applies the setter of every key of mapping `n`; an unknown key is an error.
  void fields(const YAML::Node& n, const std::string& prefix,
              const std::vector<std::pair<std::string, Setter>>& known) const {
    if (n.IsNull()) return;
    if (!n.IsMap()) throw InputError(source_ + ": '" + prefix + "' must be a mapping");
    for (const auto& item : n) {
      const std::string key = item.first.as<std::string>();
      const std::string field = prefix.empty() ? key : prefix + "." + key;
      const Setter* setter = nullptr;
      for (const auto& [name, s] : known)
        if (name == key) setter = &s;
      if (!setter) {
        std::string valid;
        for (const auto& k : known) valid += (valid.empty() ? "" : ", ") + k.first;
        throw InputError(source_ + ": unknown key " + core::quote(field) + " (valid: " + valid +
                         ")");
      }
      (*setter)(item.second, field);
    }
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

nn::Activation parseActivation(const Reader& r, const YAML::Node& n, const std::string& field) {
  const std::string s = r.scalar(n, field);
  if (s == "relu") return nn::Activation::Relu;
  if (s == "leaky_relu") return nn::Activation::LeakyRelu;
  if (s == "tanh") return nn::Activation::Tanh;
  if (s == "identity") return nn::Activation::Identity;
  r.fail(field, "must be relu, leaky_relu, tanh or identity, got " + core::quote(s));
}

const char* activationText(nn::Activation a) {
  switch (a) {
    case nn::Activation::Relu:
      return "relu";
    case nn::Activation::LeakyRelu:
      return "leaky_relu";
    case nn::Activation::Tanh:
      return "tanh";
    case nn::Activation::Identity:
      return "identity";
  }
  return "identity";
}

nn::ConvEncoder parseEncoder(const Reader& r, const YAML::Node& n, const std::string& prefix) {
  nn::ConvEncoder e;
  r.fields(n, prefix,
           {{"channels", [&](auto& v, auto& f) { e.channels = r.integer32(v, f); }},
            {"bins", [&](auto& v, auto& f) { e.bins = r.integer32(v, f); }},
            {"activation", [&](auto& v, auto& f) { e.activation = parseActivation(r, v, f); }},
            {"stages", [&](auto& v, auto& f) {
               if (!v.IsSequence()) r.fail(f, "must be a list of {out_channels, kernel, stride}");
               e.stages.clear();
               for (std::size_t i = 0; i < v.size(); ++i) {
                 nn::ConvEncoder::Stage s;
                 r.fields(v[i], f + "[" + std::to_string(i) + "]",
                          {{"out_channels",
                            [&](auto& x, auto& g) { s.out_channels = r.integer32(x, g); }},
                           {"kernel", [&](auto& x, auto& g) { s.kernel = r.integer32(x, g); }},
                           {"stride", [&](auto& x, auto& g) { s.stride = r.integer32(x, g); }}});
                 e.stages.push_back(s);
               }
             }}});
  return e;
}

void parseTd3(const Reader& r, const YAML::Node& n, Td3Config& c) {
  const auto f32 = [&](float& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) {
      out = static_cast<float>(r.number(v, f));
    };
  };
  const auto f64 = [&](double& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.number(v, f); };
  };
  const auto i32 = [&](int& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.integer32(v, f); };
  };
  const auto i64 = [&](std::int64_t& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.integer(v, f); };
  };
  r.fields(n, "td3",
           {{"actor_hidden", [&](auto& v, auto& f) { c.actor_hidden = r.widths(v, f); }},
            {"critic_hidden", [&](auto& v, auto& f) { c.critic_hidden = r.widths(v, f); }},
            {"encoder",
             [&](auto& v, auto& f) {
               if (v.IsNull())
                 c.encoder.reset();
               else
                 c.encoder = parseEncoder(r, v, f);
             }},
            {"num_critics", i32(c.num_critics)},
            {"gamma", f32(c.gamma)},
            {"tau", f32(c.tau)},
            {"actor_lr", f64(c.actor_lr)},
            {"critic_lr", f64(c.critic_lr)},
            {"adam_beta1", f64(c.adam_beta1)},
            {"adam_beta2", f64(c.adam_beta2)},
            {"adam_eps", f64(c.adam_eps)},
            {"batch_size", i32(c.batch_size)},
            {"policy_delay", i32(c.policy_delay)},
            {"target_noise", f32(c.target_noise)},
            {"target_noise_clip", f32(c.target_noise_clip)},
            {"exploration_noise", f32(c.exploration_noise)},
            {"exploration_noise_final", f32(c.exploration_noise_final)},
            {"exploration_decay_steps", i64(c.exploration_decay_steps)},
            {"buffer_size", i64(c.buffer_size)},
            {"warmup_steps", i64(c.warmup_steps)},
            {"train_freq", i32(c.train_freq)},
            {"gradient_steps", i32(c.gradient_steps)},
            {"gradient_chunks", i32(c.gradient_chunks)}});
}

void parsePpo(const Reader& r, const YAML::Node& n, PpoConfig& c) {
  const auto f32 = [&](float& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) {
      out = static_cast<float>(r.number(v, f));
    };
  };
  const auto f64 = [&](double& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.number(v, f); };
  };
  const auto i32 = [&](int& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.integer32(v, f); };
  };
  const auto flag = [&](bool& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) {
      const std::string s = r.scalar(v, f);
      if (s != "true" && s != "false") r.fail(f, "must be true or false, got '" + s + "'");
      out = s == "true";
    };
  };
  r.fields(n, "ppo",
           {{"actor_hidden", [&](auto& v, auto& f) { c.actor_hidden = r.widths(v, f); }},
            {"critic_hidden", [&](auto& v, auto& f) { c.critic_hidden = r.widths(v, f); }},
            {"activation",
             [&](auto& v, auto& f) {
               c.activation = parseActivation(r, v, f);
               if (c.activation != nn::Activation::Tanh && c.activation != nn::Activation::Relu)
                 r.fail(f, "must be tanh or relu");
             }},
            {"log_std_init", f64(c.log_std_init)},
            {"encoder",
             [&](auto& v, auto& f) {
               if (v.IsNull())
                 c.encoder.reset();
               else
                 c.encoder = parseEncoder(r, v, f);
             }},
            {"ortho_init", flag(c.ortho_init)},
            {"steps_per_env", i32(c.steps_per_env)},
            {"gamma", f32(c.gamma)},
            {"gae_lambda", f32(c.gae_lambda)},
            {"epochs", i32(c.epochs)},
            {"minibatch_size", i32(c.minibatch_size)},
            {"clip_range", f32(c.clip_range)},
            {"clip_range_vf", f32(c.clip_range_vf)},
            {"ent_coef", f32(c.ent_coef)},
            {"vf_coef", f32(c.vf_coef)},
            {"max_grad_norm", f32(c.max_grad_norm)},
            {"normalize_advantage", flag(c.normalize_advantage)},
            {"target_kl", f32(c.target_kl)},
            {"learning_rate", f64(c.learning_rate)},
            {"anneal_lr", flag(c.anneal_lr)},
            {"adam_eps", f64(c.adam_eps)}});
}

void parseTrainer(const Reader& r, const YAML::Node& n, const std::filesystem::path& base_dir,
                  TrainerConfig& c) {
  const auto i64 = [&](std::int64_t& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.integer(v, f); };
  };
  const auto i32 = [&](int& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.integer32(v, f); };
  };
  const auto u64 = [&](std::uint64_t& out) {
    return [&r, &out](const YAML::Node& v, const std::string& f) { out = r.unsignedInteger(v, f); };
  };
  const auto path = [&](std::filesystem::path& out) {
    return [&r, &out, &base_dir](const YAML::Node& v, const std::string& f) {
      out = r.path(v, f, base_dir);
    };
  };
  r.fields(n, "trainer",
           {{"steps", i64(c.steps)},
            {"eval_every", i64(c.eval_every)},
            {"eval_episodes", i32(c.eval_episodes)},
            {"eval_seed", u64(c.eval_seed)},
            {"checkpoint_every", i64(c.checkpoint_every)},
            {"checkpoint", path(c.checkpoint)},
            {"log", path(c.log)},
            {"log_every", i64(c.log_every)},
            {"stats_window", i32(c.stats_window)},
            {"actor_freeze_updates", i64(c.actor_freeze_updates)},
            {"seed", u64(c.seed)},
            {"envs", i32(c.envs)},
            {"workers", i32(c.workers)}});
}

std::string boolText(bool b) {
  return b ? "true" : "false";
}

void requireAtMost(std::int64_t v, std::int64_t limit, const char* field) {
  if (v > limit)
    throw InputError(std::string(field) + " must be at most " + std::to_string(limit) +
                     " (the limit), got " + std::to_string(v));
}

std::string intList(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(v[i]);
  }
  return s + "]";
}

/// env: {file: F, ...}: the env block of F (relative to the config's folder) with the other
/// keys merged over it, so that configs share one environment and change a field or two.
/// Relative paths inside F resolve against F's folder, so the file's scenes are named from
/// there; F's folder must therefore be the config's (checked).
YAML::Node resolveEnvFile(const YAML::Node& env, const std::string& source,
                          const std::filesystem::path& base_dir) {
  if (!env.IsMap() || !env["file"]) return env;
  std::filesystem::path file = env["file"].as<std::string>();
  if (file.is_relative()) file = base_dir / file;
  const auto folder = [](const std::filesystem::path& p) {
    return std::filesystem::absolute(p).lexically_normal();
  };
  if (folder(file).parent_path() != folder(base_dir / "x").parent_path())
    throw InputError(source + ": env.file must name a file in the config's folder, got '" +
                     env["file"].as<std::string>() + "'");
  YAML::Node loaded;
  const std::string text = core::readFile(file);
  world::requireStrictYaml(text, file.string());
  try {
    loaded = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": malformed YAML: " + e.what());
  }
  if (loaded.IsMap() && loaded["env"]) loaded = loaded["env"];
  YAML::Node over = YAML::Clone(env);
  over.remove("file");
  return YAML::Load(mergeYaml(YAML::Dump(loaded), YAML::Dump(over), source));
}

std::string encoderJson(const std::optional<nn::ConvEncoder>& e) {
  if (!e) return "null";
  std::string out = "{\"channels\":" + std::to_string(e->channels) +
                    ",\"bins\":" + std::to_string(e->bins) + ",\"stages\":[";
  for (std::size_t i = 0; i < e->stages.size(); ++i) {
    const auto& s = e->stages[i];
    out += std::string(i ? "," : "") + "{\"out_channels\":" + std::to_string(s.out_channels) +
           ",\"kernel\":" + std::to_string(s.kernel) + ",\"stride\":" + std::to_string(s.stride) +
           "}";
  }
  return out + "],\"activation\":\"" + std::string(activationText(e->activation)) + "\"}";
}

}  // namespace

TrainingConfig parseTrainingConfig(const std::string& yaml, const std::string& source,
                                   const std::filesystem::path& base_dir) {
  YAML::Node root;
  world::requireStrictYaml(yaml, source);
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(source + ": a training config must be a YAML mapping");
  TrainingConfig config;
  config.source = source;
  config.base_dir = base_dir;
  const Reader r(source);
  bool has_env = false, has_td3 = false, has_ppo = false, has_appo = false;
  std::optional<std::string> algorithm;
  try {
    r.fields(root, "",
             {{"description", [&](auto& v, auto& f) { r.scalar(v, f); }},
              {"algorithm", [&](auto& v, auto& f) { algorithm = r.scalar(v, f); }},
              {"td3",
               [&](auto& v, auto&) {
                 parseTd3(r, v, config.td3);
                 has_td3 = true;
               }},
              {"ppo",
               [&](auto& v, auto&) {
                 parsePpo(r, v, config.ppo);
                 has_ppo = true;
               }},
              {"appo",
               [&](auto& v, auto&) {
                 r.fields(v, "appo", {{"min_segments", [&](auto& x, auto& f) {
                                         config.appo.min_segments = r.integer32(x, f);
                                       }}});
                 has_appo = true;
               }},
              {"trainer", [&](auto& v, auto&) { parseTrainer(r, v, base_dir, config.trainer); }},
              {"env", [&](auto& v, auto&) {
                 const YAML::Node env = resolveEnvFile(v, source, base_dir);
                 if (!env.IsMap() || !env["type"])
                   throw InputError(source + ": 'env' must be a mapping with a 'type'");
                 config.env_yaml = YAML::Dump(env);
                 has_env = true;
               }}});
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": " + e.what());
  }
  if (!has_env) throw InputError(source + ": missing the 'env' block (e.g. env: {type: pendulum})");
  if (has_td3 && has_ppo) throw InputError(source + ": give a td3: or a ppo: block, not both");
  config.algorithm = has_ppo ? Algorithm::Ppo : Algorithm::Td3;
  if (algorithm) config.algorithm = parseAlgorithm(*algorithm, source + ": field 'algorithm'");
  if (has_appo && config.algorithm != Algorithm::Appo)
    throw InputError(source + ": an appo: block needs algorithm: appo");
  if (config.algorithm == Algorithm::Td3 && has_ppo)
    throw InputError(source + ": algorithm td3 needs a td3: block, not ppo:");
  if (config.algorithm != Algorithm::Td3 && has_td3)
    throw InputError(source + ": algorithm " + algorithmName(config.algorithm) +
                     " needs a ppo: block, not td3:");
  try {
    config.validate();
    requireTrainingBudget(config);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return config;
}

void requireTrainingBudget(const TrainingConfig& config) {
  requireAtMost(config.trainer.steps, kMaxTrainSteps, "trainer.steps");
  requireAtMost(config.trainer.eval_episodes, kMaxEvalEpisodes, "trainer.eval_episodes");
  requireAtMost(config.trainer.stats_window, kMaxStatsWindow, "trainer.stats_window");
  requireAtMost(config.trainer.envs, kMaxEnvs, "trainer.envs");
  requireAtMost(config.trainer.workers, kMaxWorkers, "trainer.workers");
  const EnvironmentDims dims = environmentDims(config.env_yaml);
  if (config.algorithm == Algorithm::Td3)
    requireNetworkBudget(config.td3, dims.observation, dims.action);
  else
    requirePpoBudget(config.ppo, config.trainer.envs, dims.observation, dims.action);
}

TrainingConfig loadTrainingConfig(const std::filesystem::path& given) {
  const std::filesystem::path path = world::findDataFile(given);
  return parseTrainingConfig(
      core::readFile(path), path.string(),
      path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
}

TrainingConfig pendulumTrainingConfig() {
  TrainingConfig c;
  c.td3 = pendulumZooConfig();
  c.trainer.steps = 20'000;
  c.trainer.eval_every = 5'000;
  c.trainer.eval_episodes = 10;
  c.env_yaml = "type: pendulum";
  c.source = "built-in pendulum config";
  return c;
}

TrainingConfig pendulumPpoTrainingConfig() {
  TrainingConfig c;
  c.algorithm = Algorithm::Ppo;
  PpoConfig& p = c.ppo;  // rl-baselines3-zoo hyperparams/ppo.yml, Pendulum-v1, without gSDE
  p.steps_per_env = 1024;
  p.gae_lambda = 0.95f;
  p.gamma = 0.9f;
  p.epochs = 10;
  p.ent_coef = 0.0f;
  p.learning_rate = 1e-3;
  p.clip_range = 0.2f;
  // Without gSDE, two changes measured on seeds 11-20 (mean of 50 held-out episodes, 10 seeds:
  // -199.5 with SB3's settings, -180.5 with both): the step size decays linearly to 0, and the
  // initial std is 1 action unit (2 N m; SB3's default log std 0 is 1 N m here).
  p.anneal_lr = true;
  p.log_std_init = 0.0;
  c.trainer.envs = 4;
  c.trainer.steps = 100'000;
  c.trainer.eval_every = 20'000;
  c.trainer.eval_episodes = 50;
  c.trainer.log_every = 4096;
  c.env_yaml = "type: pendulum";
  c.source = "built-in pendulum PPO config";
  return c;
}

std::string td3ConfigJson(const Td3Config& c) {
  const std::string encoder = encoderJson(c.encoder);
  return "{\"actor_hidden\":" + intList(c.actor_hidden) +
         ",\"critic_hidden\":" + intList(c.critic_hidden) + ",\"encoder\":" + encoder +
         ",\"num_critics\":" + std::to_string(c.num_critics) +
         ",\"gamma\":" + nn::jsonNumber(c.gamma) + ",\"tau\":" + nn::jsonNumber(c.tau) +
         ",\"actor_lr\":" + nn::jsonNumber(c.actor_lr) +
         ",\"critic_lr\":" + nn::jsonNumber(c.critic_lr) +
         ",\"adam_beta1\":" + nn::jsonNumber(c.adam_beta1) +
         ",\"adam_beta2\":" + nn::jsonNumber(c.adam_beta2) +
         ",\"adam_eps\":" + nn::jsonNumber(c.adam_eps) +
         ",\"batch_size\":" + std::to_string(c.batch_size) +
         ",\"policy_delay\":" + std::to_string(c.policy_delay) +
         ",\"target_noise\":" + nn::jsonNumber(c.target_noise) +
         ",\"target_noise_clip\":" + nn::jsonNumber(c.target_noise_clip) +
         ",\"exploration_noise\":" + nn::jsonNumber(c.exploration_noise) +
         ",\"exploration_noise_final\":" + nn::jsonNumber(c.exploration_noise_final) +
         ",\"exploration_decay_steps\":" + std::to_string(c.exploration_decay_steps) +
         ",\"buffer_size\":" + std::to_string(c.buffer_size) +
         ",\"warmup_steps\":" + std::to_string(c.warmup_steps) +
         ",\"train_freq\":" + std::to_string(c.train_freq) +
         ",\"gradient_steps\":" + std::to_string(c.gradient_steps) +
         ",\"gradient_chunks\":" + std::to_string(c.gradient_chunks) + "}";
}

Algorithm parseAlgorithm(const std::string& name, const std::string& where) {
  if (name == "td3") return Algorithm::Td3;
  if (name == "ppo") return Algorithm::Ppo;
  if (name == "appo") return Algorithm::Appo;
  throw InputError(where + " must be td3, ppo or appo, got '" + name + "'");
}

std::string ppoConfigJson(const PpoConfig& c) {
  return "{\"actor_hidden\":" + intList(c.actor_hidden) + ",\"encoder\":" + encoderJson(c.encoder) +
         ",\"critic_hidden\":" + intList(c.critic_hidden) + ",\"activation\":\"" +
         activationText(c.activation) + "\",\"log_std_init\":" + nn::jsonNumber(c.log_std_init) +
         ",\"ortho_init\":" + boolText(c.ortho_init) +
         ",\"steps_per_env\":" + std::to_string(c.steps_per_env) +
         ",\"gamma\":" + nn::jsonNumber(c.gamma) +
         ",\"gae_lambda\":" + nn::jsonNumber(c.gae_lambda) +
         ",\"epochs\":" + std::to_string(c.epochs) +
         ",\"minibatch_size\":" + std::to_string(c.minibatch_size) +
         ",\"clip_range\":" + nn::jsonNumber(c.clip_range) +
         ",\"clip_range_vf\":" + nn::jsonNumber(c.clip_range_vf) +
         ",\"ent_coef\":" + nn::jsonNumber(c.ent_coef) +
         ",\"vf_coef\":" + nn::jsonNumber(c.vf_coef) +
         ",\"max_grad_norm\":" + nn::jsonNumber(c.max_grad_norm) +
         ",\"normalize_advantage\":" + boolText(c.normalize_advantage) +
         ",\"target_kl\":" + nn::jsonNumber(c.target_kl) +
         ",\"learning_rate\":" + nn::jsonNumber(c.learning_rate) +
         ",\"anneal_lr\":" + boolText(c.anneal_lr) + ",\"adam_eps\":" + nn::jsonNumber(c.adam_eps) +
         "}";
}

std::string trainingConfigJson(const TrainingConfig& c) {
  const TrainerConfig& t = c.trainer;
  const std::string trainer =
      "{\"steps\":" + std::to_string(t.steps) + ",\"eval_every\":" + std::to_string(t.eval_every) +
      ",\"eval_episodes\":" + std::to_string(t.eval_episodes) +
      ",\"eval_seed\":" + std::to_string(t.eval_seed) +
      ",\"checkpoint_every\":" + std::to_string(t.checkpoint_every) +
      ",\"checkpoint\":" + nn::jsonQuote(t.checkpoint.string()) +
      ",\"log\":" + nn::jsonQuote(t.log.string()) +
      ",\"log_every\":" + std::to_string(t.log_every) +
      ",\"stats_window\":" + std::to_string(t.stats_window) +
      ",\"actor_freeze_updates\":" + std::to_string(t.actor_freeze_updates) +
      ",\"seed\":" + std::to_string(t.seed) + ",\"envs\":" + std::to_string(t.envs) + "}";
  std::string algo = c.algorithm == Algorithm::Td3
                         ? "\"td3\":" + td3ConfigJson(c.td3)
                         : "\"algorithm\":\"" + std::string(algorithmName(c.algorithm)) +
                               "\",\"ppo\":" + ppoConfigJson(c.ppo);
  if (c.algorithm == Algorithm::Appo)
    algo += ",\"appo\":{\"min_segments\":" + std::to_string(c.appo.min_segments) + "}";
  return "{" + algo + ",\"trainer\":" + trainer + ",\"env\":" + nn::jsonQuote(c.env_yaml) + "}";
}

}  // namespace hybridnav::learning
