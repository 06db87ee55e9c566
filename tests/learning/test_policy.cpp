#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/nn/safetensors.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

const std::string kSpec = R"({"env":"test","observation_dim":5,"action_dim":2})";

class PolicyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hybridnav_policy_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }

  /// Message of the InputError loadPolicy throws ("" when it loads).
  static std::string loadError(const std::filesystem::path& p) {
    try {
      loadPolicy(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  /// A copy of `from` in which tensor `name` is replaced (or dropped when values is empty).
  static nn::SafeTensors withTensor(const nn::SafeTensors& from, const std::string& name,
                                    std::vector<std::int64_t> shape, std::vector<float> values) {
    nn::SafeTensors out;
    for (const auto& [k, v] : from.metadata()) out.setMetadata(k, v);
    for (const nn::TensorData& t : from.tensors()) {
      if (t.name != name) {
        out.add<float>(t.name, t.shape, from.read<float>(t.name, t.shape));
      } else if (!values.empty()) {
        out.add<float>(name, shape, values);
      }
    }
    return out;
  }

  std::filesystem::path dir_;
};

nn::Mlp smallActor(std::uint64_t seed) {
  Rng rng(seed);
  return nn::Mlp(5, nn::mlpLayers({8, 6}, 2, nn::Relu{}, nn::Tanh{}), rng);
}

}  // namespace

TEST_F(PolicyFile, RoundTripsParametersBitForBitWithPyTorchNames) {
  const nn::Mlp actor = smallActor(3);
  savePolicy(path("p.safetensors"), actor, kSpec, R"({"td3":{"gamma":0.98}})");

  // The state_dict of nn.Sequential(Linear(5, 8), ReLU(), Linear(8, 6), ReLU(), Linear(6, 2),
  // Tanh()) under "actor.".
  const nn::SafeTensors st = nn::SafeTensors::load(path("p.safetensors"));
  const std::vector<std::pair<std::string, std::vector<std::int64_t>>> names = {
      {"actor.0.weight", {8, 5}}, {"actor.0.bias", {8}},      {"actor.2.weight", {6, 8}},
      {"actor.2.bias", {6}},      {"actor.4.weight", {2, 6}}, {"actor.4.bias", {2}}};
  ASSERT_EQ(st.tensors().size(), names.size());
  for (const auto& [name, shape] : names) EXPECT_EQ(st.require(name).shape, shape) << name;
  // Row-major [out, in]: element (1, 2) of the first weight is parameter 1 * 5 + 2.
  EXPECT_EQ(st.read<float>("actor.0.weight", {8, 5})[7], actor.params()[7]);
  EXPECT_EQ(st.requireMetadata("format"), "pt");
  EXPECT_EQ(st.requireMetadata("kind"), "policy");

  LoadedPolicy p = loadPolicy(path("p.safetensors"));
  EXPECT_EQ(p.actor.inputDim(), 5);
  EXPECT_EQ(p.actor.outputDim(), 2);
  EXPECT_EQ(p.actor.layers().size(), actor.layers().size());
  ASSERT_EQ(p.actor.numParams(), actor.numParams());
  EXPECT_TRUE((p.actor.params().array() == actor.params().array()).all());
  EXPECT_EQ(p.spec_json, kSpec);
  EXPECT_EQ(p.config_json, R"({"td3":{"gamma":0.98}})");
  EXPECT_EQ(p.source, path("p.safetensors").string());

  nn::Mlp copy = actor;
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 4);
  EXPECT_TRUE((p.actor.forward(x).array() == copy.forward(x).array()).all());
}

TEST_F(PolicyFile, RoundTripsConvEncodersAndLeakyRelu) {
  nn::ConvEncoder enc;
  enc.channels = 2;
  enc.bins = 12;
  enc.stages = {{4, 3, 2}, {3, 2, 1}};
  enc.activation = nn::Activation::LeakyRelu;
  std::vector<nn::Layer> layers = nn::convEncoderLayers(enc, 3);
  for (const nn::Layer& l : nn::mlpLayers({7}, 2, nn::LeakyRelu{0.2f}, nn::Tanh{}))
    layers.push_back(l);
  Rng rng(5);
  const nn::Mlp actor(2 * 12 + 3, layers, rng);
  savePolicy(path("conv.safetensors"), actor, kSpec, "");
  LoadedPolicy p = loadPolicy(path("conv.safetensors"));
  EXPECT_EQ(p.config_json, "{}");
  ASSERT_EQ(p.actor.numParams(), actor.numParams());
  EXPECT_TRUE((p.actor.params().array() == actor.params().array()).all());
  nn::Mlp copy = actor;
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(27, 3);
  EXPECT_TRUE((p.actor.forward(x).array() == copy.forward(x).array()).all());
  const nn::SafeTensors st = nn::SafeTensors::load(path("conv.safetensors"));
  EXPECT_EQ(st.require("actor.0.weight").shape, (std::vector<std::int64_t>{4, 2, 3}));
}

TEST_F(PolicyFile, RefusesTensorsThatDoNotMatchTheArchitecture) {
  savePolicy(path("p.safetensors"), smallActor(1), kSpec, "{}");
  const nn::SafeTensors good = nn::SafeTensors::load(path("p.safetensors"));

  withTensor(good, "actor.2.weight", {6, 9}, std::vector<float>(54, 0.0f)).save(path("a"));
  EXPECT_EQ(loadError(path("a")), path("a").string() +
                                      ": tensor 'actor.2.weight' has shape [6, 9], the "
                                      "architecture needs [6, 8]");

  withTensor(good, "actor.4.bias", {}, {}).save(path("b"));
  EXPECT_NE(loadError(path("b")).find("missing tensor 'actor.4.bias'"), std::string::npos);

  nn::SafeTensors extra = good;
  extra.add<float>("critic.0.weight", {1}, std::vector<float>{1.0f});
  extra.save(path("c"));
  EXPECT_NE(loadError(path("c")).find("unexpected tensor 'critic.0.weight'"), std::string::npos);

  std::vector<float> nan(6, 0.0f);
  nan[3] = std::numeric_limits<float>::quiet_NaN();
  withTensor(good, "actor.2.bias", {6}, nan).save(path("d"));
  EXPECT_NE(loadError(path("d")).find("'actor.2.bias' holds a non-finite value"),
            std::string::npos);
}

TEST_F(PolicyFile, RefusesBadMetadataAndCorruptFiles) {
  savePolicy(path("p.safetensors"), smallActor(1), kSpec, "{}");
  const nn::SafeTensors good = nn::SafeTensors::load(path("p.safetensors"));

  nn::SafeTensors bad = good;
  bad.setMetadata(
      "architecture",
      R"({"input_dim":5,"layers":[{"type":"Linear","out_features":8},{"type":"GELU"}]})");
  bad.save(path("a"));
  EXPECT_NE(loadError(path("a")).find("unknown layer type 'GELU'"), std::string::npos);

  bad = good;
  bad.setMetadata("kind", "optimizer");
  bad.save(path("b"));
  EXPECT_NE(loadError(path("b")).find("not a hybridnav policy"), std::string::npos);

  bad = good;
  bad.setMetadata("spec", "{\"env\":");
  bad.save(path("c"));
  EXPECT_NE(loadError(path("c")).find("metadata 'spec'"), std::string::npos);

  const std::string bytes = hybridnav::core::readFile(path("p.safetensors"));
  hybridnav::core::writeFileAtomic(path("truncated"), bytes.substr(0, bytes.size() - 5));
  EXPECT_NE(loadError(path("truncated")).find(path("truncated").string()), std::string::npos);
  hybridnav::core::writeFileAtomic(path("text"), "this is not a policy file");
  EXPECT_NE(loadError(path("text")).find("header length"), std::string::npos);

  EXPECT_THROW(savePolicy(path("x"), smallActor(1), "[1,2]", "{}"), InputError);
  EXPECT_THROW(savePolicy(path("x"), smallActor(1), kSpec, "{oops}"), InputError);
}

TEST_F(PolicyFile, RequireSpecNamesTheFirstDifferingField) {
  savePolicy(path("p.safetensors"), smallActor(1), kSpec, "{}");
  const LoadedPolicy p = loadPolicy(path("p.safetensors"));
  EXPECT_NO_THROW(requireSpec(p, R"({"action_dim":2,"observation_dim":5,"env":"test"})"));
  try {
    requireSpec(p, R"({"env":"test","observation_dim":7,"action_dim":2})");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path("p.safetensors").string() +
                  ": policy does not fit this environment: spec field 'observation_dim' is 5 in "
                  "the policy, 7 in the environment");
  }
  EXPECT_THROW(requireSpec(p, R"({"env":"test","observation_dim":5,"action_dim":2,"k":3})"),
               InputError);
}

TEST_F(PolicyFile, CarriesTheWaypointRuleItWasTrainedWith) {
  const std::string spec = R"({"env":"x","observation_dim":5,"action_dim":2})";
  savePolicy(path("local.safetensors"), smallActor(1), spec, "{}");
  EXPECT_FALSE(loadPolicy(path("local.safetensors")).waypoints().has_value());
  savePolicy(path("path.safetensors"), smallActor(1), spec, "{}",
             R"({"spacing":1.25,"switch_radius":0.5})");
  const auto w = loadPolicy(path("path.safetensors")).waypoints();
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->first, 1.25);
  EXPECT_EQ(w->second, 0.5);
  savePolicy(path("bad.safetensors"), smallActor(1), spec, "{}", R"({"spacing":-1})");
  EXPECT_THROW(loadPolicy(path("bad.safetensors")).waypoints(), InputError);
  EXPECT_THROW(savePolicy(path("x.safetensors"), smallActor(1), spec, "{}", "not json"),
               InputError);
}
