#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace hybridnav::core {

/// \brief Small, fast, portable random generator (xoshiro256++ seeded by splitmix64).
///
/// Used everywhere randomness appears so that one seed gives the same result on every
/// standard library (std distributions are implementation-defined). Copyable: copying the
/// generator copies its state.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    for (auto& s : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
    has_spare_ = false;
  }

  /// \brief Next raw 64-bit value.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// \brief Uniform double in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// \brief Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// \brief Uniform integer in [0, n), n > 0 (Lemire's multiply-shift, negligible bias).
  std::uint64_t uniformIndex(std::uint64_t n) {
    __extension__ using U128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<U128>(next()) * n) >> 64);
  }
  /// \brief Uniform integer in [lo, hi] inclusive.
  int uniformInt(int lo, int hi) {
    return lo + static_cast<int>(uniformIndex(static_cast<std::uint64_t>(hi - lo) + 1));
  }
  /// \brief True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
  /// \brief Standard normal sample (Marsaglia polar method).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

  /// \brief A seed for an independent child stream (e.g. one per episode or component).
  std::uint64_t fork() { return next() ^ 0xD1B54A32D192ED03ull; }

  /// \brief The complete generator state (xoshiro words and the cached normal), e.g. for
  /// checkpoints: setState(state()) continues the stream exactly.
  struct State {
    std::uint64_t words[4]{};
    double spare = 0.0;
    bool has_spare = false;
  };
  State state() const {
    State st;
    for (int i = 0; i < 4; ++i) st.words[i] = s_[i];
    st.spare = spare_;
    st.has_spare = has_spare_;
    return st;
  }
  void setState(const State& st) {
    for (int i = 0; i < 4; ++i) s_[i] = st.words[i];
    spare_ = st.spare;
    has_spare_ = st.has_spare;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hybridnav::core
