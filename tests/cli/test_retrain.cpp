// Short runs of shipped training configs give the tensors they gave before the code moved:
// the digests below were taken from the same commands built from the tree before learning/ was
// split into nn/ and its concerns (and the trainers renamed). The products run on OpenBLAS with
// the core type the environment pins (OPENBLAS_CORETYPE=Haswell): the same float sums on every
// x86-64 machine that has it, where oneDNN would choose kernels by the CPU it finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "hybridnav/nn/safetensors.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace nn = hybridnav::nn;

/// FNV-1a (64 bit) over every tensor, by name: name, dtype, shape (int64, little-endian) and
/// bytes; the metadata (which holds the output paths) is left out.
std::uint64_t tensorDigest(const nn::SafeTensors& st) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto feed = [&](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= p[k];
      h *= 0x100000001b3ull;
    }
  };
  std::vector<const nn::TensorData*> order;
  for (const auto& t : st.tensors()) order.push_back(&t);
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->name < b->name; });
  for (const nn::TensorData* t : order) {
    const std::string dtype = nn::dtypeName(t->dtype);
    feed(t->name.data(), t->name.size() + 1);  // with its terminating zero
    feed(dtype.data(), dtype.size() + 1);
    for (std::int64_t d : t->shape) {
      unsigned char le[8];
      for (int b = 0; b < 8; ++b)
        le[b] = static_cast<unsigned char>(static_cast<std::uint64_t>(d) >> (8 * b));
      feed(le, 8);
    }
    feed(t->bytes.data(), t->bytes.size());
  }
  return h;
}

/// Trains `config` for `steps` with the CLI and returns the digest of the policy it wrote.
std::uint64_t retrain(const std::string& config, long steps) {
  const fs::path dir = fs::temp_directory_path() / ("hybridnav_retrain_" + config);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cmd = "HYBRIDNAV_GEMM=openblas '" + std::string(HYBRIDNAV_CLI_BINARY) +
                          "' train --config '" + HYBRIDNAV_SOURCE_DIR + "/data/configs/" + config +
                          ".yaml' --steps " + std::to_string(steps) + " --workers 2 --out '" +
                          (dir / "p.safetensors").string() + "' --checkpoint '" +
                          (dir / "p.ckpt").string() + "' --log '" + (dir / "p.csv").string() +
                          "' >/dev/null 2>'" + (dir / "err").string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::uint64_t digest = tensorDigest(nn::SafeTensors::load(dir / "p.safetensors"));
  fs::remove_all(dir);
  return digest;
}

/// Runs `hybridnav study tasks` with short training into a fresh folder and returns the
/// digest of each method's policy, by method.
std::vector<std::pair<std::string, std::uint64_t>> studyPolicies(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hybridnav_study_" + name);
  fs::remove_all(dir);
  const std::string cmd = "'" + std::string(HYBRIDNAV_CLI_BINARY) + "' study tasks --configs '" +
                          HYBRIDNAV_SOURCE_DIR + "/data/configs' --out '" + dir.string() +
                          "' --steps 6000 --episodes 2 --retrain >/dev/null 2>'" +
                          fs::temp_directory_path().string() + "/hybridnav_study_" + name + ".err'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::vector<std::pair<std::string, std::uint64_t>> out;
  for (const char* method : {"e2e", "addpg", "appo"})
    out.emplace_back(
        method,
        tensorDigest(nn::SafeTensors::load(dir / (std::string(method) + "_office.safetensors"))));
  fs::remove_all(dir);
  return out;
}

}  // namespace

TEST(Retrain, ShortRunsOfTheShippedConfigsGiveTheTensorsTheyGaveBeforeTheMove) {
#ifdef HYBRIDNAV_TEST_SANITIZED
  GTEST_SKIP() << "a PPO rollout of 8 x 1024 steps takes minutes under the sanitizers";
#endif
  // TD3 (td3_clean: 5,000 warm-up steps, then 1,000 with updates).
  EXPECT_EQ(retrain("td3_clean", 6000), 0xb3840e3abdb61a70ull);
  // PPO with the Conv1d encoder (ppo_jackal_conv: one rollout of 8 x 1024 steps and its epochs).
  EXPECT_EQ(retrain("ppo_jackal_conv", 9000), 0xaedec0e97c1b23e9ull);
}

TEST(Retrain, TheStudysMethodsTrainTheSameOnAQuietAndOnABusyMachine) {
#ifdef HYBRIDNAV_TEST_SANITIZED
  GTEST_SKIP() << "three trainings and their evaluations take minutes under the sanitizers";
#endif
  // End-to-end DDPG, ADDPG (local targets from the global planner) and asynchronous PPO, each
  // from its config's seed; the second time beside two spinning threads.
  const auto quiet = studyPolicies("quiet");
  std::vector<std::pair<std::string, std::uint64_t>> busy;
  {
    hybridnav::test::BusyLoad load(2);
    busy = studyPolicies("busy");
  }
  ASSERT_EQ(quiet.size(), busy.size());
  for (std::size_t k = 0; k < quiet.size(); ++k)
    EXPECT_EQ(quiet[k].second, busy[k].second) << quiet[k].first;
}
