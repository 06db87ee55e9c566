// ROS map_server maps: a YAML description plus a PGM image.
//
// Thresholding follows nav2_map_server's loadMapFromFile (map_io.cpp): with the sample v
// scaled to a brightness s = v / maxval, the occupancy is p = 1 - s (p = s when negate), and
// in trinary mode p > occupied_thresh is occupied, p < free_thresh is free, anything else
// (including p exactly on a threshold) unknown. Our grid is trinary, so scale mode keeps the
// same two thresholds and maps nav2's in-between percentages to unknown (a PGM has no alpha
// channel, so scale and trinary agree cell for cell). Raw mode reads the brightness scaled to
// 0..255 as an occupancy percentage q, negate ignored as in nav2: q > 100 is unknown, and
// q / 100 goes through the same two thresholds (0 free, 100 occupied with the usual ones).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/map_io.hpp"
#include "hybridnav/world/numbers.hpp"
#include "hybridnav/world/yaml_keys.hpp"

namespace hybridnav::world {
namespace {

enum class MapMode { Trinary, Scale, Raw };

struct MapYaml {
  std::filesystem::path image;
  double resolution = 0.0;
  Vec2 origin{};
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.25;
  MapMode mode = MapMode::Trinary;
};

/// Grey image, samples row-major with row 0 at the top.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> samples;
};

std::string shown(const YAML::Node& node) {
  if (node.IsScalar()) return core::quote(node.Scalar());
  return node.IsSequence() ? "a sequence" : "a map";
}

YAML::Node requireField(const YAML::Node& doc, const char* key, const std::string& src) {
  const YAML::Node node = doc[key];
  if (!node.IsDefined() || node.IsNull())
    throw core::InputError(src + ": missing field '" + key + "'");
  return node;
}

double readNumber(const YAML::Node& node, const std::string& field, const std::string& src) {
  const std::optional<double> v = node.IsScalar() ? parseDecimal(node.Scalar()) : std::nullopt;
  if (!v)
    throw core::InputError(src + ": field '" + field + "' must be a finite decimal number, got " +
                           shown(node));
  return *v;
}

double readThreshold(const YAML::Node& doc, const char* key, const std::string& src) {
  const double v = readNumber(requireField(doc, key, src), key, src);
  if (v < 0.0 || v > 1.0)
    throw core::InputError(src + ": field '" + key + "' must be in [0, 1], got " +
                           std::to_string(v));
  return v;
}

MapYaml parseMapYaml(std::string_view yaml_text, const std::filesystem::path& yaml_path) {
  const std::string src = yaml_path.string();
  YAML::Node doc;
  const std::string text(yaml_text);
  requireStrictYaml(text, src);
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw core::InputError(src + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                           ": " + e.msg);
  }
  if (!doc.IsMap()) throw core::InputError(src + ": expected a YAML map of map_server fields");

  MapYaml m;
  const YAML::Node image = requireField(doc, "image", src);
  if (!image.IsScalar() || image.Scalar().empty())
    throw core::InputError(src + ": field 'image' must be a non-empty file name");
  m.image = image.Scalar();
  if (m.image.is_relative()) m.image = yaml_path.parent_path() / m.image;

  m.resolution = readNumber(requireField(doc, "resolution", src), "resolution", src);
  if (!(m.resolution > 0.0))
    throw core::InputError(src + ": field 'resolution' must be positive, got " +
                           std::to_string(m.resolution));

  const YAML::Node origin = requireField(doc, "origin", src);
  if (!origin.IsSequence())
    throw core::InputError(src + ": field 'origin' must be a sequence [x, y, yaw], got " +
                           shown(origin));
  if (origin.size() != 3)
    throw core::InputError(src + ": field 'origin' must have 3 elements [x, y, yaw], got " +
                           std::to_string(origin.size()));
  m.origin = {readNumber(origin[0], "origin[0]", src), readNumber(origin[1], "origin[1]", src)};
  const double yaw = readNumber(origin[2], "origin[2]", src);
  if (yaw != 0.0)
    throw core::InputError(src + ": field 'origin': yaw " + std::to_string(yaw) +
                           " is not supported (grids are axis-aligned; rotate the image instead)");

  const YAML::Node negate = requireField(doc, "negate", src);
  try {
    const int n = negate.as<int>();
    if (n != 0 && n != 1)
      throw core::InputError(src + ": field 'negate' must be 0 or 1, got " + shown(negate));
    m.negate = n == 1;
  } catch (const YAML::Exception&) {
    try {
      m.negate = negate.as<bool>();
    } catch (const YAML::Exception&) {
      throw core::InputError(src + ": field 'negate' must be 0, 1, true or false, got " +
                             shown(negate));
    }
  }

  m.occupied_thresh = readThreshold(doc, "occupied_thresh", src);
  m.free_thresh = readThreshold(doc, "free_thresh", src);
  if (m.free_thresh > m.occupied_thresh)
    throw core::InputError(src + ": field 'free_thresh' (" + std::to_string(m.free_thresh) +
                           ") exceeds 'occupied_thresh' (" + std::to_string(m.occupied_thresh) +
                           ")");

  const YAML::Node mode = doc["mode"];
  if (mode.IsDefined() && !mode.IsNull()) {
    const std::string s = mode.IsScalar() ? mode.Scalar() : "";
    if (s == "trinary") {
      m.mode = MapMode::Trinary;
    } else if (s == "scale") {
      m.mode = MapMode::Scale;
    } else if (s == "raw") {
      m.mode = MapMode::Raw;
    } else {
      throw core::InputError(src + ": field 'mode' must be trinary, scale or raw, got " +
                             shown(mode));
    }
  }
  return m;
}

/// Reads the PGM header and raster (Netpbm: P5 binary, 1 byte per sample for maxval < 256,
/// else 2 bytes big-endian; P2 ASCII decimal samples). Comments run from '#' to end of line.
class PgmParser {
 public:
  PgmParser(std::string_view bytes, const std::string& source) : b_(bytes), src_(source) {}

  PgmImage parse() {
    if (b_.size() < 2 || b_[0] != 'P' || (b_[1] != '5' && b_[1] != '2'))
      fail("not a PGM image (expected magic P5 or P2, got " +
           core::quote(b_.substr(0, std::min<std::size_t>(2, b_.size()))) + ")");
    const bool binary = b_[1] == '5';
    pos_ = 2;
    PgmImage img;
    img.width = headerInt("width", 1, kMaxGridSide);
    img.height = headerInt("height", 1, kMaxGridSide);
    img.maxval = headerInt("maxval", 1, 65535);
    const auto count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
    if (count > kMaxGridCells)
      fail(std::to_string(img.width) + " x " + std::to_string(img.height) +
           " pixels exceed the limit of " + std::to_string(kMaxGridCells) + " grid cells");
    if (binary) {
      if (pos_ >= b_.size() || !isSpace(b_[pos_])) fail("malformed header after maxval");
      ++pos_;
      const std::size_t bytes_per_sample = img.maxval < 256 ? 1 : 2;
      const std::size_t available = b_.size() - pos_;
      if (available < count * bytes_per_sample)
        fail("truncated pixel data: " + std::to_string(img.width) + " x " +
             std::to_string(img.height) + " needs " + std::to_string(count * bytes_per_sample) +
             " bytes, file has " + std::to_string(available));
      img.samples.resize(count);
      const auto* p = reinterpret_cast<const unsigned char*>(b_.data() + pos_);
      if (bytes_per_sample == 1) {
        for (std::size_t k = 0; k < count; ++k) img.samples[k] = p[k];
      } else {
        for (std::size_t k = 0; k < count; ++k)
          img.samples[k] = static_cast<std::uint16_t>((p[2 * k] << 8) | p[2 * k + 1]);
      }
      for (std::size_t k = 0; k < count; ++k)
        if (img.samples[k] > img.maxval) badSample(k, img.samples[k], img);
    } else {
      // Each ASCII sample takes a digit and a separator: bound the allocation by the file.
      if (count > b_.size() - pos_) fail("truncated pixel data: too few samples");
      img.samples.resize(count);
      for (std::size_t k = 0; k < count; ++k) {
        skipSpaceAndComments();
        if (pos_ >= b_.size())
          fail("truncated pixel data: expected " + std::to_string(count) + " samples, got " +
               std::to_string(k));
        const long long v = readInt();
        if (v < 0) fail("malformed sample " + std::to_string(k));
        if (v > img.maxval) badSample(k, v, img);
        img.samples[k] = static_cast<std::uint16_t>(v);
      }
    }
    return img;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw core::InputError(src_ + ": " + what);
  }
  [[noreturn]] void badSample(std::size_t k, long long v, const PgmImage& img) const {
    fail("sample " + std::to_string(v) + " at pixel (" + std::to_string(k % img.width) + ", " +
         std::to_string(k / img.width) + ") exceeds maxval " + std::to_string(img.maxval));
  }
  static bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  void skipSpaceAndComments() {
    while (pos_ < b_.size()) {
      if (isSpace(b_[pos_])) {
        ++pos_;
      } else if (b_[pos_] == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }
  /// Decimal integer at pos_, or -1 when no digit is there; huge values saturate at
  /// kSaturation so that the caller's range check reports them.
  long long readInt() {
    constexpr long long kSaturation = 1'000'000'000'000LL;
    const std::size_t start = pos_;
    long long v = 0;
    while (pos_ < b_.size() && b_[pos_] >= '0' && b_[pos_] <= '9') {
      v = std::min(v * 10 + (b_[pos_] - '0'), kSaturation);
      ++pos_;
    }
    if (pos_ == start) return -1;
    if (pos_ < b_.size() && !isSpace(b_[pos_]) && b_[pos_] != '#') return -1;
    return v;
  }
  int headerInt(const char* field, long long lo, long long hi) {
    skipSpaceAndComments();
    const long long v = readInt();
    if (v < 0) fail(std::string("malformed header: expected the ") + field + " as an integer");
    if (v < lo || v > hi)
      fail(std::string("malformed header: ") + field + " must be in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "], got " + std::to_string(v));
    return static_cast<int>(v);
  }

  std::string_view b_;
  const std::string& src_;
  std::size_t pos_ = 0;
};

CellState classify(double p, const MapYaml& m) {
  if (m.occupied_thresh < p) return CellState::Occupied;
  if (p < m.free_thresh) return CellState::Free;
  return CellState::Unknown;
}

/// Cell state of every possible sample value 0..maxval.
std::vector<CellState> stateTable(const MapYaml& m, int maxval) {
  std::vector<CellState> table(static_cast<std::size_t>(maxval) + 1);
  const double range = maxval;
  for (int v = 0; v <= maxval; ++v) {
    CellState s;
    if (m.mode == MapMode::Raw) {
      const long q = std::lround(v * 255.0 / range);
      s = q > 100 ? CellState::Unknown : classify(static_cast<double>(q) / 100.0, m);
    } else {
      s = classify(m.negate ? v / range : (maxval - v) / range, m);
    }
    table[static_cast<std::size_t>(v)] = s;
  }
  return table;
}

OccupancyGrid buildGrid(const MapYaml& m, std::string_view image_bytes,
                        const std::filesystem::path& yaml_path) {
  PgmImage img;
  try {
    img = PgmParser(image_bytes, m.image.string()).parse();
  } catch (const core::InputError& e) {
    throw core::InputError(yaml_path.string() + ": field 'image': " + e.what());
  }
  const std::vector<CellState> table = stateTable(m, img.maxval);
  OccupancyGrid grid(img.width, img.height, m.resolution, m.origin);
  for (int y = 0; y < img.height; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width);
    const int j = img.height - 1 - y;
    for (int x = 0; x < img.width; ++x) grid.set(x, j, table[img.samples[row + x]]);
  }
  return grid;
}

}  // namespace

OccupancyGrid loadMapServer(const std::filesystem::path& yaml_path) {
  const MapYaml m = parseMapYaml(core::readFile(yaml_path), yaml_path);
  std::string image;
  try {
    image = core::readFile(m.image);
  } catch (const core::InputError& e) {
    throw core::InputError(yaml_path.string() + ": field 'image': " + e.what());
  }
  return buildGrid(m, image, yaml_path);
}

OccupancyGrid parseMapServer(std::string_view yaml_text, std::string_view image_bytes,
                             const std::filesystem::path& yaml_path) {
  return buildGrid(parseMapYaml(yaml_text, yaml_path), image_bytes, yaml_path);
}

}  // namespace hybridnav::world
