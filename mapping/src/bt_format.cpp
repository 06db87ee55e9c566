#include "bt_format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "hybridnav/core/error.hpp"

namespace hybridnav::mapping::bt {
namespace {

constexpr std::string_view kFirstLine = "# Octomap OcTree binary file";

/// A header value for a message: as it is when short and printable, else a placeholder, so
/// that the message stays one line.
std::string shown(std::string_view v) {
  if (v.size() > 40) return "(a " + std::to_string(v.size()) + "-character value)";
  for (const char c : v)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)
      return "(a value with unprintable bytes)";
  std::string out(1, '\'');
  out.append(v);
  out += '\'';
  return out;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

struct Header {
  std::optional<std::string_view> id, size, res;
  std::size_t data_start = 0;
};

/// Reads the header lines up to and including `data`; throws on anything OctoMap would not
/// read as the same header.
Header readHeader(std::string_view bytes, const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw core::InputError(source + ": .bt header: " + what);
  };
  if (bytes.substr(0, kFirstLine.size()) != kFirstLine)
    throw core::InputError(source + ": not an OctoMap binary (.bt) file (the first line is not '" +
                           std::string(kFirstLine) + "')");
  Header h;
  std::size_t pos = bytes.find('\n');
  int line_no = 1;
  while (true) {
    if (pos == std::string_view::npos) fail("ends before its 'data' line");
    ++pos;
    ++line_no;
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) fail("ends before its 'data' line");
    const std::string_view line = trim(bytes.substr(pos, end - pos));
    pos = end;
    if (line.empty() || line.front() == '#') continue;
    const std::size_t gap = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, gap);
    const std::string_view value = gap == std::string_view::npos ? "" : trim(line.substr(gap));
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (key == "data") {
      if (!value.empty()) fail(where + "'data' must stand alone on its line");
      h.data_start = end + 1;
      return h;
    }
    std::optional<std::string_view>* field = key == "id"     ? &h.id
                                             : key == "size" ? &h.size
                                             : key == "res"  ? &h.res
                                                             : nullptr;
    if (!field) fail(where + "unknown keyword " + shown(key) + " (expected id, size, res, data)");
    if (*field) fail(where + "'" + std::string(key) + "' given twice");
    if (value.empty()) fail(where + "'" + std::string(key) + "' has no value");
    *field = value;
  }
}

std::uint64_t parseSize(std::string_view s, const std::string& source) {
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() ||
      v > std::numeric_limits<std::uint32_t>::max())
    throw core::InputError(source + ": .bt header: 'size' must be a node count in [0, 2^32), got " +
                           shown(s));
  return v;
}

double parseResolution(std::string_view s, const std::string& source) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
    throw core::InputError(source + ": .bt header: 'res' must be a finite number, got " + shown(s));
  if (!(v >= kMinResolution && v <= kMaxResolution)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    throw core::InputError(source + ": .bt header: 'res' " + buf + " m is outside [" +
                           std::to_string(kMinResolution) + ", " + std::to_string(kMaxResolution) +
                           "] m");
  }
  return v;
}

/// Children of one bitfield: how many exist and how many of those are inner nodes.
struct Children {
  int all = 0, inner = 0;
};
Children children(unsigned char low, unsigned char high) {
  Children c;
  for (const unsigned char byte : {low, high})
    for (int i = 0; i < 4; ++i) {
      const int bits = (byte >> (2 * i)) & 3;
      c.all += bits != 0;
      c.inner += bits == 3;
    }
  return c;
}

/// Walks the pre-order stream without recursion; returns the number of nodes.
std::uint64_t walk(std::string_view data, std::uint64_t declared, const std::string& source) {
  const auto fail = [&](std::size_t offset, const std::string& what) {
    throw core::InputError(source + ": .bt data: " + what + " (node stream byte " +
                           std::to_string(offset) + " of " + std::to_string(data.size()) + ")");
  };
  struct Open {
    int depth;          // of the node whose bitfield was read
    int inner_pending;  // its inner children whose subtrees are still to come
  };
  std::array<Open, kTreeDepth + 1> stack{};
  int top = -1;
  std::size_t pos = 0;
  std::uint64_t nodes = 1;  // the root
  int depth = 0;            // of the node whose bitfield comes next
  while (true) {
    if (pos + 2 > data.size())
      fail(pos, "truncated: a node's child bitfield needs 2 bytes, " +
                    std::to_string(data.size() - pos) + " left");
    const Children c =
        children(static_cast<unsigned char>(data[pos]), static_cast<unsigned char>(data[pos + 1]));
    if (depth > 0 && c.all == 0) fail(pos, "an inner node without children");
    if (c.all > 0 && depth >= kTreeDepth)
      fail(pos, "the tree is deeper than OctoMap's " + std::to_string(kTreeDepth) + " levels");
    pos += 2;
    nodes += static_cast<std::uint64_t>(c.all);
    if (nodes > declared)
      fail(pos, "more nodes than the header's size " + std::to_string(declared));
    stack[static_cast<std::size_t>(++top)] = {depth, c.inner};
    // The next bitfield belongs to the first pending inner child of the deepest open node.
    while (top >= 0 && stack[static_cast<std::size_t>(top)].inner_pending == 0) --top;
    if (top < 0) break;
    --stack[static_cast<std::size_t>(top)].inner_pending;
    depth = stack[static_cast<std::size_t>(top)].depth + 1;
  }
  if (pos != data.size())
    fail(pos, std::to_string(data.size() - pos) + " bytes after the end of the tree");
  return nodes;
}

}  // namespace

Checked check(std::string_view bytes, const std::string& source) {
  const Header h = readHeader(bytes, source);
  if (!h.id) throw core::InputError(source + ": .bt header: missing 'id'");
  if (!h.size) throw core::InputError(source + ": .bt header: missing 'size'");
  if (!h.res) throw core::InputError(source + ": .bt header: missing 'res'");
  if (*h.id != "OcTree")
    throw core::InputError(source + ": .bt header: tree type " + shown(*h.id) +
                           " is not supported (expected 'OcTree')");
  Checked out;
  out.nodes = parseSize(*h.size, source);
  out.resolution = parseResolution(*h.res, source);
  out.data = bytes.substr(h.data_start);
  // Each inner node takes 2 bytes and has at most 8 children.
  const std::uint64_t most = 1 + 4 * static_cast<std::uint64_t>(out.data.size());
  if (out.nodes == 0) {
    if (!out.data.empty())
      throw core::InputError(source + ": .bt data: " + std::to_string(out.data.size()) +
                             " bytes after an empty tree (size 0)");
  } else if (out.nodes > most) {
    throw core::InputError(source + ": .bt header: 'size' " + std::to_string(out.nodes) +
                           " nodes cannot fit in " + std::to_string(out.data.size()) +
                           " bytes of node stream (at most " + std::to_string(most) + ")");
  } else {
    const std::uint64_t counted = walk(out.data, out.nodes, source);
    if (counted != out.nodes)
      throw core::InputError(source + ": .bt data: the stream holds " + std::to_string(counted) +
                             " nodes, the header's size says " + std::to_string(out.nodes));
  }
  return out;
}

}  // namespace hybridnav::mapping::bt
