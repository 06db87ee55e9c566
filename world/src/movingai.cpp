// MovingAI grid benchmarks (Sturtevant, "Benchmarks for Grid-Based Pathfinding", 2012):
// `.map` = header `type octile`, `height H`, `width W`, `map`, then H rows of W characters;
// `.scen` = `version 1` then tab-separated `bucket map width height sx sy gx gy length`.
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/map_io.hpp"

namespace hybridnav::world {
namespace {

/// Line-by-line reader over a whole file, CRLF tolerant, with 1-based line numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++line_number_;
    return true;
  }
  int lineNumber() const { return line_number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

template <typename T>
bool parseNumber(std::string_view s, T& out) {
  s = trim(s);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
}

bool isPassable(char c) {
  return c == '.' || c == 'G';
}

}  // namespace

OccupancyGrid loadMovingAiMap(const std::filesystem::path& path) {
  return parseMovingAiMap(core::readFile(path), path.string());
}

std::vector<MovingAiScenario> loadMovingAiScen(const std::filesystem::path& path) {
  return parseMovingAiScen(core::readFile(path), path.string());
}

OccupancyGrid parseMovingAiMap(std::string_view text, const std::string& src) {
  LineReader lines(text);
  auto where = [&](int line) { return src + ":" + std::to_string(line) + ": "; };

  int width = 0, height = 0;
  bool has_type = false;
  std::string_view line;
  while (true) {
    if (!lines.next(line)) throw core::InputError(src + ": missing 'map' line after the header");
    line = trim(line);
    if (line.empty()) continue;
    if (line == "map") break;
    const std::size_t space = line.find(' ');
    const std::string_view key = line.substr(0, space);
    const std::string_view value =
        space == std::string_view::npos ? std::string_view{} : trim(line.substr(space + 1));
    if (key == "type") {
      if (value != "octile")
        throw core::InputError(where(lines.lineNumber()) + "unsupported map type " +
                               core::quote(value) + " (expected octile)");
      has_type = true;
    } else if (key == "height" || key == "width") {
      int v = 0;
      if (!parseNumber(value, v) || v <= 0 || v > kMaxGridSide)
        throw core::InputError(where(lines.lineNumber()) + "field '" + std::string(key) +
                               "' must be an integer in [1, " + std::to_string(kMaxGridSide) +
                               "], got " + core::quote(value));
      (key == "height" ? height : width) = v;
    } else {
      throw core::InputError(where(lines.lineNumber()) + "unexpected header line " +
                             core::quote(line));
    }
  }
  if (!has_type) throw core::InputError(src + ": missing header field 'type'");
  if (height == 0) throw core::InputError(src + ": missing header field 'height'");
  if (width == 0) throw core::InputError(src + ": missing header field 'width'");
  // Bounds before the allocation: the grid limit, and rows the file can actually hold.
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (cells > kMaxGridCells)
    throw core::InputError(src + ": " + std::to_string(width) + " x " + std::to_string(height) +
                           " cells exceed the limit of " + std::to_string(kMaxGridCells) +
                           " grid cells");
  if (cells > text.size())
    throw core::InputError(src + ": expected " + std::to_string(height) + " map rows of " +
                           std::to_string(width) + " characters, the file has " +
                           std::to_string(text.size()) + " bytes");

  OccupancyGrid grid(width, height, 1.0, {0.0, 0.0}, CellState::Occupied);
  for (int y = 0; y < height; ++y) {
    if (!lines.next(line))
      throw core::InputError(src + ": expected " + std::to_string(height) + " map rows, found " +
                             std::to_string(y));
    if (static_cast<int>(line.size()) != width)
      throw core::InputError(where(lines.lineNumber()) + "map row " + std::to_string(y) + " has " +
                             std::to_string(line.size()) + " characters, expected width " +
                             std::to_string(width));
    const int j = height - 1 - y;
    for (int x = 0; x < width; ++x)
      if (isPassable(line[static_cast<std::size_t>(x)])) grid.set(x, j, CellState::Free);
  }
  // Text after the map is tolerated only behind a blank line (some copies carry a citation);
  // a non-blank line right after the last row means the file has more rows than its height.
  if (lines.next(line) && !trim(line).empty())
    throw core::InputError(where(lines.lineNumber()) + "more map rows than height " +
                           std::to_string(height));
  return grid;
}

std::vector<MovingAiScenario> parseMovingAiScen(std::string_view text, const std::string& src) {
  LineReader lines(text);
  auto where = [&](int line) { return src + ":" + std::to_string(line) + ": "; };

  std::string_view line;
  if (!lines.next(line)) throw core::InputError(src + ": empty scenario file");
  line = trim(line);
  double version = 0.0;
  if (!line.starts_with("version ") || !parseNumber(line.substr(8), version) || version != 1.0)
    throw core::InputError(where(1) + "expected header 'version 1', got " + core::quote(line));

  std::vector<MovingAiScenario> out;
  while (lines.next(line)) {
    if (trim(line).empty()) continue;
    std::vector<std::string_view> f;
    std::size_t start = 0;
    while (true) {
      const std::size_t tab = line.find('\t', start);
      f.push_back(line.substr(start, tab == std::string_view::npos ? tab : tab - start));
      if (tab == std::string_view::npos) break;
      start = tab + 1;
    }
    if (f.size() != 9)
      throw core::InputError(where(lines.lineNumber()) + "expected 9 tab-separated fields, got " +
                             std::to_string(f.size()));
    MovingAiScenario s;
    s.map = std::string(trim(f[1]));
    static constexpr const char* kNames[] = {"bucket", "map",     "width",
                                             "height", "start_x", "start_y",
                                             "goal_x", "goal_y",  "optimal_length"};
    int* ints[] = {&s.bucket,  nullptr,    &s.width,  &s.height,
                   &s.start_x, &s.start_y, &s.goal_x, &s.goal_y};
    for (std::size_t k = 0; k < 8; ++k) {
      if (!ints[k]) continue;
      if (!parseNumber(f[k], *ints[k]))
        throw core::InputError(where(lines.lineNumber()) + "field '" + kNames[k] +
                               "' must be an integer, got " + core::quote(f[k]));
    }
    if (!parseNumber(f[8], s.optimal_length) || !std::isfinite(s.optimal_length) ||
        !(s.optimal_length >= 0.0))
      throw core::InputError(where(lines.lineNumber()) +
                             "field 'optimal_length' must be a finite number >= 0, got " +
                             core::quote(f[8]));
    if (s.width <= 0 || s.height <= 0 || s.start_x < 0 || s.start_x >= s.width || s.goal_x < 0 ||
        s.goal_x >= s.width || s.start_y < 0 || s.start_y >= s.height || s.goal_y < 0 ||
        s.goal_y >= s.height)
      throw core::InputError(where(lines.lineNumber()) + "start or goal outside the " +
                             std::to_string(s.width) + " x " + std::to_string(s.height) + " map");
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace hybridnav::world
