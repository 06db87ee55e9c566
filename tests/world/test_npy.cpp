#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/limits.hpp"
#include "hybridnav/world/npy.hpp"
#include "loader_fixtures.hpp"
#include "test_support.hpp"

using namespace hybridnav::world;
using hybridnav::test::expectInputError;
using hybridnav::test::TempDir;

namespace {

/// A .npy file as numpy.save writes it: magic, version, header length, the dict padded with
/// spaces and a newline so that the data starts at a multiple of 64 bytes.
std::string npy(const std::string& dict, const std::string& data, int major = 1) {
  const std::size_t prefix = major == 1 ? 10 : 12;
  std::string header = dict;
  while ((prefix + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out("\x93NUMPY", 6);
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  for (std::size_t k = 0; k < len_bytes; ++k)
    out.push_back(static_cast<char>((header.size() >> (8 * k)) & 0xFF));
  return out + header + data;
}

std::string dict(const std::string& descr, const std::string& shape,
                 const std::string& order = "False") {
  return "{'descr': '" + descr + "', 'fortran_order': " + order + ", 'shape': " + shape + ", }";
}

/// Little-endian bytes of an integer of `size` bytes (zero-extended beyond 8).
std::string le(std::uint64_t v, std::size_t size) {
  std::string s;
  for (std::size_t k = 0; k < size; ++k)
    s.push_back(k < 8 ? static_cast<char>((v >> (8 * k)) & 0xFF) : '\0');
  return s;
}

std::string f32(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return le(u, 4);
}

std::string f64(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  return le(u, 8);
}

std::uint64_t twos(std::int64_t v) {
  return static_cast<std::uint64_t>(v);
}

}  // namespace

TEST(Npy, IntegerDtypes) {
  const NpyArray a = parseNpy(npy(dict("<i8", "(2, 2)"), le(twos(-3), 8) + le(0, 8) + le(7, 8) +
                                                             le(twos(std::int64_t{1} << 40), 8)),
                              "a.npy");
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(a.dtype, "<i8");
  EXPECT_EQ(a.data, (std::vector<double>{-3, 0, 7, 1099511627776.0}));
  EXPECT_EQ(a.at(1, 0), 7.0);

  EXPECT_EQ(
      parseNpy(npy(dict("<i4", "(3,)"), le(twos(-1), 4) + le(5, 4) + le(0x7FFFFFFF, 4)), "b.npy")
          .data,
      (std::vector<double>{-1, 5, 2147483647}));
  EXPECT_EQ(parseNpy(npy(dict("|u1", "(3,)"), le(0, 1) + le(200, 1) + le(255, 1)), "c.npy").data,
            (std::vector<double>{0, 200, 255}));
  EXPECT_EQ(parseNpy(npy(dict("|i1", "(2,)"), le(0x80, 1) + le(0x7F, 1)), "d.npy").data,
            (std::vector<double>{-128, 127}));
  EXPECT_EQ(parseNpy(npy(dict("<u2", "(2,)"), le(65535, 2) + le(258, 2)), "e.npy").data,
            (std::vector<double>{65535, 258}));
  EXPECT_EQ(parseNpy(npy(dict("<i2", "(1,)"), le(0xFFFE, 2)), "f.npy").data,
            (std::vector<double>{-2}));
  EXPECT_EQ(parseNpy(npy(dict("<u4", "(1,)"), le(0xFFFFFFFF, 4)), "g.npy").data,
            (std::vector<double>{4294967295.0}));
  EXPECT_EQ(parseNpy(npy(dict("<u8", "(1,)"), le(std::uint64_t{1} << 53, 8)), "h.npy").data,
            (std::vector<double>{9007199254740992.0}));
  EXPECT_EQ(parseNpy(npy(dict("|b1", "(3,)"), le(1, 1) + le(0, 1) + le(1, 1)), "i.npy").data,
            (std::vector<double>{1, 0, 1}));
}

TEST(Npy, FloatDtypes) {
  const NpyArray f = parseNpy(npy(dict("<f4", "(2,)"), f32(1.5f) + f32(-0.1f)), "f.npy");
  EXPECT_EQ(f.data, (std::vector<double>{1.5, static_cast<double>(-0.1f)}));
  const NpyArray d = parseNpy(
      npy(dict("<f8", "(3,)"), f64(3.141592653589793) + f64(-1e300) + f64(std::nan(""))), "d.npy");
  EXPECT_EQ(d.data[0], 3.141592653589793);
  EXPECT_EQ(d.data[1], -1e300);
  EXPECT_TRUE(std::isnan(d.data[2]));
}

TEST(Npy, ShapesAreRowMajor) {
  std::string data;
  for (int k = 0; k < 24; ++k) data += le(static_cast<std::uint64_t>(k), 1);
  const NpyArray a = parseNpy(npy(dict("|u1", "(2, 3, 4)"), data), "a.npy");
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{2, 3, 4}));
  // Element [i][j][k] sits at 12 i + 4 j + k.
  EXPECT_EQ(a.data[1 * 12 + 2 * 4 + 3], 23.0);
  EXPECT_EQ(a.data[0 * 12 + 1 * 4 + 0], 4.0);

  const NpyArray scalar = parseNpy(npy(dict("<f8", "()"), f64(2.5)), "s.npy");
  EXPECT_TRUE(scalar.shape.empty());
  EXPECT_EQ(scalar.data, (std::vector<double>{2.5}));

  const NpyArray empty = parseNpy(npy(dict("<i8", "(0, 3)"), ""), "e.npy");
  EXPECT_EQ(empty.shape, (std::vector<std::size_t>{0, 3}));
  EXPECT_TRUE(empty.data.empty());

  // Key order and quotes are free in a Python dict literal.
  const NpyArray reordered = parseNpy(
      npy("{\"shape\": (2,), \"fortran_order\": False, \"descr\": \"|u1\"}", le(9, 1) + le(8, 1)),
      "r.npy");
  EXPECT_EQ(reordered.data, (std::vector<double>{9, 8}));
}

TEST(Npy, Versions2And3HaveFourByteHeaderLength) {
  for (int major : {2, 3}) {
    const NpyArray a = parseNpy(npy(dict("<i4", "(2,)"), le(11, 4) + le(12, 4), major), "v.npy");
    EXPECT_EQ(a.data, (std::vector<double>{11, 12})) << major;
  }
}

TEST(Npy, ReadsFilesAndNamesThemInErrors) {
  TempDir dir;
  const auto p = dir.write("grid.npy", npy(dict("<i8", "(1, 2)"), le(1, 8) + le(0, 8)));
  EXPECT_EQ(readNpy(p).data, (std::vector<double>{1, 0}));
  expectInputError([&] { readNpy(dir.path() / "absent.npy"); }, {"absent.npy"});
  const auto f = dir.write("fortran.npy", npy(dict("<i8", "(1, 2)", "True"), le(1, 8) + le(0, 8)));
  expectInputError([&] { readNpy(f); }, {"fortran.npy", "fortran_order"});
}

TEST(Npy, EchoedHeaderStaysOnOneLine) {
  // The header ends with its newline; an error that echoes it must escape it.
  const std::string bytes = npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1,) ]", "");
  hybridnav::test::expectOneLineInputError([&] { parseNpy(bytes, "x.npy"); }, {"x.npy", "\\n"});
}

TEST(Npy, ElementCountIsBoundedBeforeTheData) {
  std::string shape = "(";
  shape += std::to_string(kMaxNpyElements + 1);
  shape += ",)";
  expectInputError([&] { parseNpy(npy(dict("|b1", shape), ""), "x.npy"); },
                   {"x.npy", std::to_string(kMaxNpyElements)});
}

TEST(Npy, RejectsUnsupportedAndMalformedInput) {
  const auto bad = [](const std::string& bytes, const std::string& part) {
    expectInputError([&] { parseNpy(bytes, "x.npy"); }, {"x.npy", part});
  };
  bad(npy(dict(">i8", "(1,)"), le(0, 8)), "'>i8'");
  bad(npy(dict("<c16", "(1,)"), le(0, 16)), "'<c16'");
  bad(npy(dict("|O", "(1,)"), le(0, 8)), "'|O'");
  bad(npy("{'descr': [('a', '<i4')], 'fortran_order': False, 'shape': (1,), }", le(0, 4)),
      "structured");
  bad(npy(dict("<i8", "(2, 2)"), le(0, 8) + le(0, 8) + le(0, 8)), "truncated");
  bad(npy(dict("<i4", "(1,)"), le(0, 4) + le(0, 1)), "after the array data");
  bad(npy(dict("<i8", "(1,)"), le(std::uint64_t{1} << 60, 8)), "2^53");
  bad(npy(dict("<i8", "(a,)"), le(0, 8)), "shape");
  bad(npy("{'descr': '<i8', 'shape': (1,), }", le(0, 8)), "fortran_order");
  bad(npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1,), 'x': 1}", le(0, 8)), "'x'");
  bad(npy(dict("<i8", "(1,)"), le(0, 8)).substr(0, 40), "truncated");
  bad("PK\x03\x04 not a numpy file", "magic");
  std::string v4 = npy(dict("<i8", "(1,)"), le(0, 8));
  v4[6] = 4;
  bad(v4, "version 4.0");
}

TEST(Npy, RealBarnGridMatchesTextDump) {
  const auto grid = hybridnav::test::sharedData("barn/grid_files/grid_0.npy");
  const auto text = hybridnav::test::sharedData("barn/barn_grids.txt");
  if (!std::filesystem::exists(grid) || !std::filesystem::exists(text))
    GTEST_SKIP() << "no shared BARN data";
  const NpyArray a = readNpy(grid);
  EXPECT_EQ(a.dtype, "<i8");
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{30, 30}));
  std::ifstream in(text);
  std::string line;
  while (std::getline(in, line) && line != "world 0") {
  }
  ASSERT_EQ(line, "world 0");
  for (std::size_t r = 0; r < 30; ++r) {
    ASSERT_TRUE(std::getline(in, line));
    ASSERT_EQ(line.size(), 30u);
    for (std::size_t c = 0; c < 30; ++c)
      EXPECT_EQ(a.at(r, c), line[c] == '#' ? 1.0 : 0.0) << r << ", " << c;
  }
}
