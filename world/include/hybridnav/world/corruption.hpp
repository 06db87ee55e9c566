#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/world/lidar_spec.hpp"

namespace hybridnav::world {

/// \brief When a corruption model draws its randomness.
enum class CorruptionMode {
  Episode,  ///< drawn once per episode and kept for every scan (a damaged sensor)
  Scan,     ///< drawn anew for every scan
};

/// \brief One way a LiDAR scan gets corrupted.
///
/// A model is an immutable configuration: every random draw comes from the generator passed
/// to apply(). Replaying the same generator state on the same sensor therefore reproduces the
/// same corruption, which is how Corruption makes damage persistent for an episode.
class CorruptionModel {
 public:
  virtual ~CorruptionModel() = default;
  /// \brief Corrupts one scan in place (ranges in m, one per beam of `spec`).
  virtual void apply(std::span<float> ranges, const LidarSpec& spec, core::Rng& rng) const = 0;
  /// \brief The model in spec-string form without its mode, e.g. "dropout:p=0.1,to=max".
  virtual std::string toString() const = 0;
  /// \brief Throws InputError when the model cannot work with this sensor (a sector wider
  /// than the field of view).
  virtual void check(const LidarSpec& /*spec*/) const {}
};

/// \brief A seeded pipeline of corruption models applied in order to each scan.
///
/// Models imitate an imperfect sensor (random portions of the scan set to zero, as used to
/// train damage-robust local policies) and ordinary LiDAR errors:
/// - `sectors`: k sectors of a given angular width (or a total fraction of the field of
///   view split into k sectors) read 0. A sector of width w covers round(w / fov * beams)
///   consecutive beams (at least one); on a full circle sectors wrap around beam 0, on a
///   partial field of view they stay inside it. Unless `overlap=1`, sectors are disjoint and
///   separated by at least one intact beam; when k sectors do not fit that way they are
///   placed independently and may overlap.
/// - `dropout`: each beam independently with probability p reads 0 (or max_range, `to=max`).
/// - `noise`: additive Gaussian noise, sigma in m or, with `relative=1`, sigma * range.
/// - `spikes`: with probability p a beam reads a uniform value in [min_range, max_range].
/// - `bias`: range * scale + offset.
/// Noise, spikes and bias keep zeros (dead beams) at zero and clamp to [min_range, max_range].
///
/// Spec-string grammar (the CLI's `--corruption`):
/// ```
///   spec   := "" | "none" | model ("+" model)*
///   model  := name [":" param ("," param)*]
///   param  := key "=" value[unit]          unit := deg | rad | m | %
/// ```
/// Keys (`*` = required; angles without a unit are radians, lengths metres):
/// - `sectors`: k (count, 1), width* (angle) or fraction* (of the fov, `25%` or `0.25`),
///   overlap (0|1, 0), mode (episode)
/// - `dropout`: p* (probability or %), to (zero|max, zero), mode (scan)
/// - `noise`: sigma* (m; a factor or % when relative=1), relative (0|1, 0), mode (scan)
/// - `spikes`: p*, mode (scan)
/// - `bias`: offset (m, 0), scale (factor, 1), at least one of them; mode (episode)
///
/// Example: `sectors:k=3,width=20deg+noise:sigma=0.02`, `sectors:fraction=25%,k=2`.
///
/// An Episode-mode stage keeps a generator state drawn at reset() and replays it on every
/// scan, so its damage (which sectors are dead, which beams drop out) stays fixed for the
/// episode; a Scan-mode stage draws from a stream that advances with every scan. Every stage
/// has its own streams forked from the seed, so adding a stage does not change the draws of
/// the others. Copying a Corruption copies its state.
class Corruption {
 public:
  /// \brief No corruption.
  Corruption() = default;

  /// \brief Parses a spec string (see the class comment); throws InputError naming the bad
  /// token and listing the valid model names or keys.
  static Corruption parse(std::string_view spec);

  /// \brief Appends a model applied after the existing ones.
  Corruption& add(std::shared_ptr<const CorruptionModel> model, CorruptionMode mode);

  /// \brief Starts a new episode: reseeds every stage and redraws persistent damage.
  void reset(std::uint64_t seed);
  /// \brief Corrupts one scan in place (ranges in m, size spec.beams).
  void apply(std::span<float> ranges, const LidarSpec& spec);
  /// \brief Beams that read 0 because of Episode-mode damage this episode (true = damaged),
  /// e.g. to draw the dead sectors.
  std::vector<bool> damagedMask(const LidarSpec& spec) const;
  /// \brief Throws InputError when a model cannot work with this sensor.
  void check(const LidarSpec& spec) const;

  /// \brief The pipeline as a spec string with every key and mode spelled out ("none" when
  /// empty); parse(toString()) gives the same pipeline.
  std::string toString() const;
  bool empty() const { return stages_.empty(); }
  std::size_t size() const { return stages_.size(); }

 private:
  struct Stage {
    std::shared_ptr<const CorruptionModel> model;
    CorruptionMode mode = CorruptionMode::Scan;
    core::Rng episode_rng;  ///< replayed for every scan in Episode mode
    core::Rng scan_rng;     ///< advances with every scan in Scan mode
  };
  std::vector<Stage> stages_;
  std::uint64_t seed_ = 0;
};

}  // namespace hybridnav::world
