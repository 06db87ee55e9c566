// Private: the small tensor helpers that checkpoints of every trainer share.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/adam.hpp"
#include "hybridnav/nn/json.hpp"
#include "hybridnav/nn/safetensors.hpp"

namespace hybridnav::learning::detail {

template <class T>
void addScalar(nn::SafeTensors& st, const std::string& name, T value) {
  st.add<T>(name, {}, std::vector<T>{value});
}

template <class T>
T readScalar(const nn::SafeTensors& st, const std::string& name) {
  return st.read<T>(name, {})[0];
}

inline std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}

inline std::string stringOf(const std::vector<std::uint8_t>& v) {
  return {v.begin(), v.end()};
}

inline void addRng(nn::SafeTensors& st, const std::string& name, const core::Rng& rng) {
  const core::Rng::State s = rng.state();
  st.add<std::uint64_t>(
      name, {6},
      std::vector<std::uint64_t>{s.words[0], s.words[1], s.words[2], s.words[3],
                                 std::bit_cast<std::uint64_t>(s.spare), s.has_spare ? 1u : 0u});
}

inline void readRng(const nn::SafeTensors& st, const std::string& name, core::Rng& rng) {
  const std::vector<std::uint64_t> v = st.read<std::uint64_t>(name, {6});
  if ((v[0] | v[1] | v[2] | v[3]) == 0 || v[5] > 1)
    throw core::InputError(st.source() + ": tensor '" + name + "' is not a valid generator state");
  core::Rng::State s;
  for (int i = 0; i < 4; ++i) s.words[i] = v[static_cast<std::size_t>(i)];
  s.spare = std::bit_cast<double>(v[4]);
  s.has_spare = v[5] == 1;
  rng.setState(s);
}

inline void addAdam(nn::SafeTensors& st, const std::string& name, const nn::Adam& adam) {
  const auto n = static_cast<std::size_t>(adam.firstMoment().size());
  st.add<float>(name + ".m", {static_cast<std::int64_t>(n)},
                std::span<const float>(adam.firstMoment().data(), n));
  st.add<float>(name + ".v", {static_cast<std::int64_t>(n)},
                std::span<const float>(adam.secondMoment().data(), n));
  addScalar<std::int64_t>(st, name + ".step", adam.steps());
}

inline void readAdam(const nn::SafeTensors& st, const std::string& name, nn::Adam& adam) {
  const std::int64_t n = adam.firstMoment().size();
  const std::vector<float> m = st.read<float>(name + ".m", {n});
  const std::vector<float> v = st.read<float>(name + ".v", {n});
  adam.setState(Eigen::Map<const Eigen::VectorXf>(m.data(), n),
                Eigen::Map<const Eigen::VectorXf>(v.data(), n),
                readScalar<std::int64_t>(st, name + ".step"));
}

/// Throws when two JSON texts differ, naming the first differing field, e.g. "ckpt: written
/// for a different td3 configuration: td3.gamma is 0.98 in the checkpoint, 0.99 in the config".
inline void requireSameJson(const std::string& have, const std::string& want,
                            const std::string& where, const std::string& what,
                            const std::string& field, const std::string& have_name,
                            const std::string& want_name) {
  const auto d = nn::firstDifference(nn::JsonValue::parse(have, where + ": metadata"),
                                     nn::JsonValue::parse(want, what));
  if (!d) return;
  const std::string name = d->path.empty() ? field : field + "." + d->path;
  throw core::InputError(where + ": written for a different " + what + ": " + name + " is " +
                         d->here + " in the " + have_name + ", " + d->there + " in the " +
                         want_name);
}

}  // namespace hybridnav::learning::detail
