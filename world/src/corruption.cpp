#include "hybridnav/world/corruption.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <utility>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"

namespace hybridnav::world {
namespace {

constexpr double kFullCircleTolerance = 1e-9;  // rad

// ---------------------------------------------------------------------------------------------
// Values with units, kept as written so that toString() prints them back unchanged.

enum class Unit { None, Deg, Rad, Metre, Percent };

struct Quantity {
  double value = 0.0;
  Unit unit = Unit::None;

  double si() const {
    switch (unit) {
      case Unit::Deg:
        return value * kPi / 180.0;
      case Unit::Percent:
        return value / 100.0;
      default:
        return value;
    }
  }
};

std::string formatNumber(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string_view unitName(Unit u) {
  switch (u) {
    case Unit::Deg:
      return "deg";
    case Unit::Rad:
      return "rad";
    case Unit::Metre:
      return "m";
    case Unit::Percent:
      return "%";
    case Unit::None:
      break;
  }
  return "";
}

std::string toString(const Quantity& q) {
  return formatNumber(q.value) + std::string(unitName(q.unit));
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t begin = 0;
  while (true) {
    const auto end = s.find(sep, begin);
    parts.push_back(s.substr(begin, end == std::string_view::npos ? s.npos : end - begin));
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  return parts;
}

std::string joinNames(const std::vector<std::string_view>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

double degrees(double rad) {
  return rad * 180.0 / kPi;
}

// ---------------------------------------------------------------------------------------------
// The key=value parameters of one model token, with typed, unit-checked access.

class Params {
 public:
  Params(std::string token, std::vector<std::pair<std::string, std::string>> values)
      : token_(std::move(token)), values_(std::move(values)) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw core::InputError("corruption " + core::quote(token_) + ": " + message);
  }

  bool has(std::string_view key) const { return find(key) != nullptr; }

  /// A number with one of the allowed units; Unit::None in `allowed` accepts a bare number.
  std::optional<Quantity> quantity(std::string_view key, std::vector<Unit> allowed) const {
    const std::string* text = find(key);
    if (!text) return std::nullopt;
    Quantity q;
    const char* begin = text->data();
    const char* end = begin + text->size();
    const auto res = std::from_chars(begin, end, q.value);
    if (res.ec != std::errc() || res.ptr == begin || !std::isfinite(q.value))
      fail("key '" + std::string(key) + "' has bad number " + core::quote(*text));
    const std::string_view suffix = trim(std::string_view(res.ptr, end));
    if (suffix == "deg") {
      q.unit = Unit::Deg;
    } else if (suffix == "rad") {
      q.unit = Unit::Rad;
    } else if (suffix == "m") {
      q.unit = Unit::Metre;
    } else if (suffix == "%") {
      q.unit = Unit::Percent;
    } else if (!suffix.empty()) {
      fail("unknown unit " + core::quote(suffix) + " in " +
           core::quote(std::string(key) + "=" + *text) + " (valid units: deg, rad, m, %)");
    }
    if (std::find(allowed.begin(), allowed.end(), q.unit) == allowed.end()) {
      std::vector<std::string_view> names;
      for (Unit u : allowed) names.push_back(u == Unit::None ? "no unit" : unitName(u));
      fail("key '" + std::string(key) + "' does not take unit " + core::quote(suffix) +
           " (allowed: " + joinNames(names) + ")");
    }
    return q;
  }

  Quantity required(std::string_view key, std::vector<Unit> allowed) const {
    auto q = quantity(key, std::move(allowed));
    if (!q) fail("missing required key '" + std::string(key) + "'");
    return *q;
  }

  /// A probability: a bare number in [0, 1] or a percentage in [0 %, 100 %].
  Quantity probability(std::string_view key) const {
    const Quantity q = required(key, {Unit::None, Unit::Percent});
    if (q.si() < 0.0 || q.si() > 1.0)
      fail("key '" + std::string(key) + "' must be in [0, 1], got " + toString(q));
    return q;
  }

  int count(std::string_view key, int fallback) const {
    const std::string* text = find(key);
    if (!text) return fallback;
    int v = 0;
    const auto res = std::from_chars(text->data(), text->data() + text->size(), v);
    if (res.ec != std::errc() || res.ptr != text->data() + text->size())
      fail("key '" + std::string(key) + "' must be an integer, got " + core::quote(*text));
    return v;
  }

  bool flag(std::string_view key, bool fallback) const {
    const std::string* text = find(key);
    if (!text) return fallback;
    if (*text == "1" || *text == "true") return true;
    if (*text == "0" || *text == "false") return false;
    fail("key '" + std::string(key) + "' must be 0 or 1, got " + core::quote(*text));
  }

  std::string choice(std::string_view key, const std::vector<std::string_view>& options,
                     std::string_view fallback) const {
    const std::string* text = find(key);
    if (!text) return std::string(fallback);
    if (std::find(options.begin(), options.end(), *text) == options.end())
      fail("key '" + std::string(key) + "' must be one of " + joinNames(options) + ", got " +
           core::quote(*text));
    return *text;
  }

 private:
  const std::string* find(std::string_view key) const {
    for (const auto& [k, v] : values_)
      if (k == key) return &v;
    return nullptr;
  }

  std::string token_;
  std::vector<std::pair<std::string, std::string>> values_;
};

float clampRange(double r, const LidarSpec& spec) {
  return static_cast<float>(std::clamp(r, spec.min_range, spec.max_range));
}

// ---------------------------------------------------------------------------------------------
// Models.

class Sectors final : public CorruptionModel {
 public:
  Sectors(int k, std::optional<Quantity> width, std::optional<Quantity> fraction, bool overlap)
      : k_(k), width_(width), fraction_(fraction), overlap_(overlap) {}

  void check(const LidarSpec& spec) const override {
    if (k_ > spec.beams)
      throw core::InputError("corruption '" + toString() + "': k=" + std::to_string(k_) +
                             " sectors exceed the lidar's " + std::to_string(spec.beams) +
                             " beams");
    if (width_ && width_->si() > spec.fov + kFullCircleTolerance)
      throw core::InputError("corruption '" + toString() + "': width=" + world::toString(*width_) +
                             " exceeds the lidar field of view (" +
                             formatNumber(degrees(spec.fov)) + "deg)");
  }

  void apply(std::span<float> ranges, const LidarSpec& spec, core::Rng& rng) const override {
    check(spec);
    const int n = static_cast<int>(ranges.size());
    if (n == 0) return;
    const double width = width_ ? width_->si() : fraction_->si() * spec.fov / k_;
    const int m = std::clamp(static_cast<int>(std::lround(width / spec.fov * n)), 1, n);
    const bool circle = spec.fov >= 2.0 * kPi - kFullCircleTolerance;
    const std::vector<int> starts = placeSectors(n, m, circle, rng);
    for (int s : starts)
      for (int t = 0; t < m; ++t)
        ranges[static_cast<std::size_t>(circle ? (s + t) % n : s + t)] = 0;
  }

  std::string toString() const override {
    std::string s = "sectors:k=" + std::to_string(k_);
    if (width_) s += ",width=" + world::toString(*width_);
    if (fraction_) s += ",fraction=" + world::toString(*fraction_);
    return s + ",overlap=" + (overlap_ ? "1" : "0");
  }

 private:
  /// First beam of each of k sectors of m beams on n beams (a ring when `circle`).
  std::vector<int> placeSectors(int n, int m, bool circle, core::Rng& rng) const {
    std::vector<int> starts;
    const std::int64_t k = k_;
    const bool fits = circle ? (k == 1 ? m <= n : k * (m + 1) <= n) : k * m + k - 1 <= n;
    if (overlap_ || !fits || k_ == 1) {
      const int positions = circle ? n : n - m + 1;
      for (int i = 0; i < k_; ++i)
        starts.push_back(static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(positions))));
      return starts;
    }
    // Disjoint sectors with a gap of at least one beam after each: a uniform composition of the
    // free beams (k distinct sorted slots among `slots`), rotated uniformly on a ring. Each ring
    // configuration is reached by the same number of rotations, so the placement is uniform.
    const int slots = circle ? n - k_ * m : n + 1 - k_ * m;
    const int offset =
        circle ? static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(n))) : 0;
    std::vector<int> chosen;  // Floyd's sampling of k distinct values in [0, slots)
    for (int j = slots - k_; j < slots; ++j) {
      const int t = static_cast<int>(rng.uniformIndex(static_cast<std::uint64_t>(j) + 1));
      chosen.push_back(std::find(chosen.begin(), chosen.end(), t) == chosen.end() ? t : j);
    }
    std::sort(chosen.begin(), chosen.end());
    for (int i = 0; i < k_; ++i)
      starts.push_back((offset + chosen[static_cast<std::size_t>(i)] + i * m) % n);
    return starts;
  }

  int k_;
  std::optional<Quantity> width_;
  std::optional<Quantity> fraction_;
  bool overlap_;
};

class Dropout final : public CorruptionModel {
 public:
  Dropout(Quantity p, bool to_max) : p_(p), to_max_(to_max) {}
  void apply(std::span<float> ranges, const LidarSpec& spec, core::Rng& rng) const override {
    const double p = p_.si();
    const auto value = static_cast<float>(to_max_ ? spec.max_range : 0.0);
    for (float& r : ranges)
      if (rng.bernoulli(p)) r = value;
  }
  std::string toString() const override {
    return "dropout:p=" + world::toString(p_) + ",to=" + (to_max_ ? "max" : "zero");
  }

 private:
  Quantity p_;
  bool to_max_;
};

class Noise final : public CorruptionModel {
 public:
  Noise(Quantity sigma, bool relative) : sigma_(sigma), relative_(relative) {}
  void apply(std::span<float> ranges, const LidarSpec& spec, core::Rng& rng) const override {
    const double sigma = sigma_.si();
    for (float& r : ranges) {
      const double z = rng.normal();  // drawn for every beam: a beam's noise is its own
      if (r == 0.0f) continue;
      const double s = relative_ ? sigma * r : sigma;
      r = clampRange(r + s * z, spec);
    }
  }
  std::string toString() const override {
    return "noise:sigma=" + world::toString(sigma_) + ",relative=" + (relative_ ? "1" : "0");
  }

 private:
  Quantity sigma_;
  bool relative_;
};

class Spikes final : public CorruptionModel {
 public:
  explicit Spikes(Quantity p) : p_(p) {}
  void apply(std::span<float> ranges, const LidarSpec& spec, core::Rng& rng) const override {
    const double p = p_.si();
    for (float& r : ranges) {
      const bool hit = rng.bernoulli(p);
      const double value = rng.uniform(spec.min_range, spec.max_range);
      if (hit && r != 0.0f) r = clampRange(value, spec);
    }
  }
  std::string toString() const override { return "spikes:p=" + world::toString(p_); }

 private:
  Quantity p_;
};

class Bias final : public CorruptionModel {
 public:
  Bias(Quantity offset, Quantity scale) : offset_(offset), scale_(scale) {}
  void apply(std::span<float> ranges, const LidarSpec& spec, core::Rng& /*rng*/) const override {
    const double offset = offset_.si(), scale = scale_.si();
    for (float& r : ranges)
      if (r != 0.0f) r = clampRange(static_cast<double>(r) * scale + offset, spec);
  }
  std::string toString() const override {
    return "bias:offset=" + world::toString(offset_) + ",scale=" + world::toString(scale_);
  }

 private:
  Quantity offset_;
  Quantity scale_;
};

// ---------------------------------------------------------------------------------------------
// The model table: names, keys, default modes and factories.

std::shared_ptr<const CorruptionModel> makeSectors(const Params& p) {
  const int k = p.count("k", 1);
  if (k < 1) p.fail("key 'k' must be >= 1, got " + std::to_string(k));
  if (k > kMaxLidarBeams)
    p.fail("key 'k' must be at most " + std::to_string(kMaxLidarBeams) + " (the limit), got " +
           std::to_string(k));
  const auto width = p.quantity("width", {Unit::None, Unit::Rad, Unit::Deg});
  const auto fraction = p.quantity("fraction", {Unit::None, Unit::Percent});
  if (width.has_value() == fraction.has_value())
    p.fail("give exactly one of 'width' (per sector) or 'fraction' (of the field of view)");
  if (width && !(width->si() > 0.0))
    p.fail("key 'width' must be positive, got " + toString(*width));
  if (width && width->si() > 2.0 * kPi + kFullCircleTolerance)
    p.fail("key 'width' exceeds the field of view (at most 360deg), got " + toString(*width));
  if (fraction && (!(fraction->si() > 0.0) || fraction->si() > 1.0))
    p.fail("key 'fraction' must be in (0, 1], got " + toString(*fraction));
  return std::make_shared<Sectors>(k, width, fraction, p.flag("overlap", false));
}

std::shared_ptr<const CorruptionModel> makeDropout(const Params& p) {
  return std::make_shared<Dropout>(p.probability("p"),
                                   p.choice("to", {"zero", "max"}, "zero") == "max");
}

std::shared_ptr<const CorruptionModel> makeNoise(const Params& p) {
  const bool relative = p.flag("relative", false);
  const Quantity sigma = relative ? p.required("sigma", {Unit::None, Unit::Percent})
                                  : p.required("sigma", {Unit::None, Unit::Metre});
  if (sigma.value < 0.0) p.fail("key 'sigma' must be >= 0, got " + toString(sigma));
  return std::make_shared<Noise>(sigma, relative);
}

std::shared_ptr<const CorruptionModel> makeSpikes(const Params& p) {
  return std::make_shared<Spikes>(p.probability("p"));
}

std::shared_ptr<const CorruptionModel> makeBias(const Params& p) {
  if (!p.has("offset") && !p.has("scale")) p.fail("give 'offset' (m) and/or 'scale' (factor)");
  const Quantity offset =
      p.quantity("offset", {Unit::None, Unit::Metre}).value_or(Quantity{0.0, Unit::Metre});
  const Quantity scale =
      p.quantity("scale", {Unit::None, Unit::Percent}).value_or(Quantity{1.0, Unit::None});
  if (!(scale.si() > 0.0)) p.fail("key 'scale' must be positive, got " + toString(scale));
  return std::make_shared<Bias>(offset, scale);
}

struct ModelDef {
  std::string_view name;
  std::vector<std::string_view> keys;
  CorruptionMode default_mode;
  std::shared_ptr<const CorruptionModel> (*make)(const Params&);
};

const std::vector<ModelDef>& modelDefs() {
  static const std::vector<ModelDef> defs = {
      {"sectors",
       {"k", "width", "fraction", "overlap", "mode"},
       CorruptionMode::Episode,
       &makeSectors},
      {"dropout", {"p", "to", "mode"}, CorruptionMode::Scan, &makeDropout},
      {"noise", {"sigma", "relative", "mode"}, CorruptionMode::Scan, &makeNoise},
      {"spikes", {"p", "mode"}, CorruptionMode::Scan, &makeSpikes},
      {"bias", {"offset", "scale", "mode"}, CorruptionMode::Episode, &makeBias},
  };
  return defs;
}

std::string_view modeName(CorruptionMode m) {
  return m == CorruptionMode::Episode ? "episode" : "scan";
}

}  // namespace

Corruption Corruption::parse(std::string_view spec) {
  Corruption out;
  const std::string_view whole = trim(spec);
  if (whole.empty() || whole == "none") return out;
  for (std::string_view raw : split(whole, '+')) {
    const std::string_view token = trim(raw);
    if (token.empty())
      throw core::InputError("corruption " + core::quote(whole) + ": empty model between '+'");
    const auto colon = token.find(':');
    const std::string_view name = trim(token.substr(0, colon));
    const auto def = std::find_if(modelDefs().begin(), modelDefs().end(),
                                  [&](const ModelDef& d) { return d.name == name; });
    if (def == modelDefs().end()) {
      std::vector<std::string_view> names;
      for (const auto& d : modelDefs()) names.push_back(d.name);
      throw core::InputError("corruption " + core::quote(token) + ": unknown model " +
                             core::quote(name) + " (valid models: " + joinNames(names) + ")");
    }
    std::vector<std::pair<std::string, std::string>> values;
    if (colon != std::string_view::npos) {
      for (std::string_view item : split(token.substr(colon + 1), ',')) {
        item = trim(item);
        const auto eq = item.find('=');
        const std::string_view key = trim(item.substr(0, eq));
        if (eq == std::string_view::npos || key.empty())
          throw core::InputError("corruption " + core::quote(token) + ": expected key=value, got " +
                                 core::quote(item));
        if (std::find(def->keys.begin(), def->keys.end(), key) == def->keys.end())
          throw core::InputError("corruption " + core::quote(token) + ": unknown key " +
                                 core::quote(key) + " for model '" + std::string(name) +
                                 "' (valid keys: " + joinNames(def->keys) + ")");
        for (const auto& kv : values)
          if (kv.first == key)
            throw core::InputError("corruption " + core::quote(token) + ": key '" +
                                   std::string(key) + "' given twice");
        values.emplace_back(std::string(key), std::string(trim(item.substr(eq + 1))));
      }
    }
    const Params params(std::string(token), std::move(values));
    const std::string mode =
        params.choice("mode", {"episode", "scan"}, modeName(def->default_mode));
    out.add(def->make(params), mode == "episode" ? CorruptionMode::Episode : CorruptionMode::Scan);
  }
  return out;
}

Corruption& Corruption::add(std::shared_ptr<const CorruptionModel> model, CorruptionMode mode) {
  if (!model) throw core::InputError("corruption: null model");
  stages_.push_back({std::move(model), mode, core::Rng(), core::Rng()});
  reset(seed_);
  return *this;
}

void Corruption::reset(std::uint64_t seed) {
  seed_ = seed;
  core::Rng master(seed);
  for (Stage& s : stages_) {
    core::Rng stage(master.fork());
    s.episode_rng = core::Rng(stage.fork());
    s.scan_rng = core::Rng(stage.fork());
  }
}

void Corruption::apply(std::span<float> ranges, const LidarSpec& spec) {
  if (ranges.size() != static_cast<std::size_t>(spec.beams))
    throw core::InputError("corruption: scan has " + std::to_string(ranges.size()) +
                           " ranges but lidar.beams is " + std::to_string(spec.beams));
  for (Stage& s : stages_) {
    if (s.mode == CorruptionMode::Episode) {
      core::Rng replay = s.episode_rng;
      s.model->apply(ranges, spec, replay);
    } else {
      s.model->apply(ranges, spec, s.scan_rng);
    }
  }
}

std::vector<bool> Corruption::damagedMask(const LidarSpec& spec) const {
  std::vector<float> scan(static_cast<std::size_t>(std::max(spec.beams, 0)),
                          static_cast<float>(spec.max_range));
  for (const Stage& s : stages_) {
    if (s.mode != CorruptionMode::Episode) continue;
    core::Rng replay = s.episode_rng;
    s.model->apply(scan, spec, replay);
  }
  std::vector<bool> mask(scan.size());
  for (std::size_t k = 0; k < scan.size(); ++k) mask[k] = scan[k] == 0.0f;
  return mask;
}

void Corruption::check(const LidarSpec& spec) const {
  for (const Stage& s : stages_) s.model->check(spec);
}

std::string Corruption::toString() const {
  if (stages_.empty()) return "none";
  std::string out;
  for (const Stage& s : stages_) {
    if (!out.empty()) out += "+";
    const std::string model = s.model->toString();
    out += model + (model.find(':') == std::string::npos ? ":" : ",") +
           "mode=" + std::string(modeName(s.mode));
  }
  return out;
}

}  // namespace hybridnav::world
