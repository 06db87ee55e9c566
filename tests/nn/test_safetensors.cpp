#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/safetensors.hpp"

using namespace hybridnav::nn;
using hybridnav::core::InputError;

namespace {

/// 8-byte little-endian length + header + data, assembled by hand.
std::string fileBytes(const std::string& header, const std::string& data) {
  std::string out;
  std::uint64_t n = header.size();
  for (int b = 0; b < 8; ++b) out += static_cast<char>((n >> (8 * b)) & 0xFF);
  return out + header + data;
}

// Two tensors as the safetensors reference writer lays them out: a = float32 [1, -2]
// (IEEE 754 0x3F800000, 0xC0000000, little-endian), b = uint8 [7, 8, 9]; header padded with
// four spaces to 136 bytes.
const std::string kHeader =
    R"({"__metadata__":{"k":"v"},"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
    R"("b":{"dtype":"U8","shape":[3],"data_offsets":[8,11]}}    )";
const std::string kData("\x00\x00\x80\x3F\x00\x00\x00\xC0\x07\x08\x09", 11);

std::string loadError(const std::string& bytes) {
  try {
    SafeTensors::deserialize(bytes, "model.safetensors");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string header(const std::string& tensors) {
  std::string h = "{" + tensors + "}";
  h.resize((h.size() + 7) / 8 * 8, ' ');
  return h;
}

std::filesystem::path tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hybridnav_" + name + "_" +
                    std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST(Safetensors, WritesTheReferenceBytes) {
  ASSERT_EQ(kHeader.size() % 8, 0u);
  SafeTensors st;
  st.add<float>("a", {2}, std::vector<float>{1.0f, -2.0f});
  st.add<std::uint8_t>("b", {3}, std::vector<std::uint8_t>{7, 8, 9});
  st.setMetadata("k", "v");
  EXPECT_EQ(st.serialize(), fileBytes(kHeader, kData));
}

TEST(Safetensors, ReadsAHandBuiltFile) {
  const SafeTensors st = SafeTensors::deserialize(fileBytes(kHeader, kData), "hand.safetensors");
  EXPECT_EQ(st.read<float>("a", {2}), (std::vector<float>{1.0f, -2.0f}));
  EXPECT_EQ(st.read<std::uint8_t>("b", {3}), (std::vector<std::uint8_t>{7, 8, 9}));
  EXPECT_EQ(st.metadataValue("k"), "v");
  EXPECT_FALSE(st.metadataValue("x").has_value());
  ASSERT_EQ(st.tensors().size(), 2u);
  EXPECT_EQ(st.tensors()[0].name, "a");
  EXPECT_EQ(st.source(), "hand.safetensors");
}

TEST(Safetensors, AlignsEachTensorToItsElementSize) {
  SafeTensors st;
  st.add<std::uint8_t>("flags", {3}, std::vector<std::uint8_t>{1, 0, 1});
  st.add<float>("w", {1}, std::vector<float>{0.5f});
  st.add<double>("d", {}, std::vector<double>{2.25});  // 0-rank scalar
  st.add<std::int64_t>("i", {2}, std::vector<std::int64_t>{-3, 1LL << 40});
  st.add<std::uint64_t>("u", {1}, std::vector<std::uint64_t>{~0ull});
  const std::string bytes = st.serialize();
  const SafeTensors back = SafeTensors::deserialize(bytes, "x");
  // 8-byte dtypes first in insertion order, then F32, then U8.
  ASSERT_EQ(back.tensors().size(), 5u);
  EXPECT_EQ(back.tensors()[0].name, "d");
  EXPECT_EQ(back.tensors()[1].name, "i");
  EXPECT_EQ(back.tensors()[2].name, "u");
  EXPECT_EQ(back.tensors()[3].name, "w");
  EXPECT_EQ(back.tensors()[4].name, "flags");
  std::uint64_t n = 0;
  for (int b = 0; b < 8; ++b) n |= std::uint64_t(static_cast<unsigned char>(bytes[b])) << (8 * b);
  EXPECT_EQ(n % 8, 0u);
  EXPECT_EQ(bytes.size(), 8 + n + 8 + 16 + 8 + 4 + 3);
  EXPECT_EQ(back.read<double>("d", {}), std::vector<double>{2.25});
  EXPECT_EQ(back.read<std::int64_t>("i", {2}), (std::vector<std::int64_t>{-3, 1LL << 40}));
  EXPECT_EQ(back.read<std::uint64_t>("u", {1}), std::vector<std::uint64_t>{~0ull});
  EXPECT_EQ(back.readAny<std::uint8_t>("flags"), (std::vector<std::uint8_t>{1, 0, 1}));
}

TEST(Safetensors, EmptyTensorsAndEmptyFiles) {
  // Empty vectors may hold null data pointers: no copy may reach memcpy with them (UBSan).
  SafeTensors st;
  st.add<float>("empty", {0, 4}, std::vector<float>{});
  st.add<double>("d", {0}, std::vector<double>{});
  st.add<std::int64_t>("i", {3, 0}, std::vector<std::int64_t>{});
  st.add<std::uint64_t>("u", {0}, std::vector<std::uint64_t>{});
  st.add<std::uint8_t>("b", {0}, std::vector<std::uint8_t>{});
  const SafeTensors back = SafeTensors::deserialize(st.serialize(), "x");
  EXPECT_TRUE(back.read<float>("empty", {0, 4}).empty());
  EXPECT_TRUE(back.readAny<double>("d").empty());
  EXPECT_TRUE(back.read<std::int64_t>("i", {3, 0}).empty());
  EXPECT_TRUE(back.readAny<std::uint64_t>("u").empty());
  EXPECT_TRUE(back.readAny<std::uint8_t>("b").empty());
  EXPECT_TRUE(SafeTensors::deserialize(SafeTensors().serialize(), "x").tensors().empty());
}

TEST(Safetensors, TypedReadsNameTheFileAndTensor) {
  const SafeTensors st = SafeTensors::deserialize(fileBytes(kHeader, kData), "hand.safetensors");
  const auto error = [&](auto&& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error([&] {
              st.read<float>("a", {1, 2});
            }),
            "hand.safetensors: tensor 'a' has shape [2], expected [1, 2]");
  EXPECT_EQ(error([&] { st.read<double>("a", {2}); }),
            "hand.safetensors: tensor 'a' has dtype F32, expected F64");
  EXPECT_EQ(error([&] { st.require("c"); }), "hand.safetensors: missing tensor 'c'");
  EXPECT_EQ(error([&] { st.requireMetadata("spec"); }),
            "hand.safetensors: metadata has no 'spec' entry");
}

TEST(Safetensors, AddRejectsBadTensors) {
  SafeTensors st;
  st.add<float>("a", {2}, std::vector<float>{1, 2});
  EXPECT_THROW(st.add<float>("a", {1}, std::vector<float>{1}), InputError);
  EXPECT_THROW(st.add<float>("__metadata__", {1}, std::vector<float>{1}), InputError);
  EXPECT_THROW(st.add<float>("", {1}, std::vector<float>{1}), InputError);
  EXPECT_THROW(st.add<float>("b", {3}, std::vector<float>{1, 2}), InputError);
  EXPECT_THROW(st.add<float>("c", {-1}, std::vector<float>{}), InputError);
}

TEST(Safetensors, RejectsMalformedFilesWithAClearMessage) {
  const auto f32 = [](const std::string& name, const std::string& shape, int begin, int end) {
    return "\"" + name + R"(":{"dtype":"F32","shape":)" + shape + R"(,"data_offsets":[)" +
           std::to_string(begin) + "," + std::to_string(end) + "]}";
  };
  const std::string eight(8, '\0');
  struct Case {
    std::string bytes;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"abc", "shorter than the 8-byte header length"},
      {fileBytes(kHeader, kData).substr(0, 100), "exceeds the file size"},
      {fileBytes("[1, 2]  ", ""), "does not start with '{'"},
      {fileBytes(header(f32("a", "[2]", 0, 8) + ","), eight), "header JSON"},
      {fileBytes(header(R"("a":{"dtype":"BF16","shape":[4],"data_offsets":[0,8]})"), eight),
       "unsupported dtype 'BF16'"},
      {fileBytes(header(f32("a", "[3]", 0, 8)), eight), "shape [3] of F32 needs 12 bytes"},
      {fileBytes(header(f32("a", "[-2]", 0, 8)), eight), "non-negative integer"},
      {fileBytes(header(f32("a", "[2.0]", 0, 8)), eight), "non-negative integer"},
      {fileBytes(header(f32("a", "[4]", 0, 16)), eight), "outside the 8 data bytes"},
      {fileBytes(header(f32("a", "[1]", 4, 8)), eight), "starts at data byte 4, expected 0"},
      {fileBytes(header(f32("a", "[2]", 0, 8) + "," + f32("b", "[1]", 4, 8)), eight),
       "tensor 'b' starts at data byte 4, expected 8"},
      {fileBytes(header(f32("a", "[1]", 0, 4)), eight), "cover 4 of 8 data bytes"},
      {fileBytes(header(R"("__metadata__":{"n":1})"), ""), "entry 'n' must be a string"},
      {fileBytes(header(R"("__metadata__":[])"), ""), "__metadata__ must be an object"},
      {fileBytes(header(f32("a", "[2]", 0, 8) + "," + f32("a", "[2]", 0, 8)), eight),
       "duplicate key"},
      {fileBytes(header(R"("a":{"dtype":"F32","shape":[2],"data_offsets":[0,8],"x":1})"), eight),
       "unknown field 'x'"},
      {fileBytes(header(R"("a":{"dtype":"F32","shape":[2]})"), eight),
       "needs dtype, shape and data_offsets"},
      {fileBytes(header(R"("a":{"dtype":"F32","shape":[2],"data_offsets":[8,0]})"), eight),
       "data_offsets [8, 0]"},
      {fileBytes(header(R"("a":{"dtype":"F32","shape":[4611686018427387904,4],)"
                        R"("data_offsets":[0,8]})"),
                 eight),
       "too many"},
  };
  for (const Case& c : cases) {
    const std::string e = loadError(c.bytes);
    EXPECT_NE(e.find("model.safetensors: "), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << "got: " << e << "\nwant: " << c.message;
  }
}

TEST(Safetensors, SavesAtomicallyAndLoadsBack) {
  const auto dir = tempDir("safetensors");
  SafeTensors st;
  st.add<float>("w", {2, 2}, std::vector<float>{1, 2, 3, 4});
  st.setMetadata("spec", R"({"obs":3})");
  st.save(dir / "m.safetensors");
  st.save(dir / "m.safetensors");  // overwrite
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  const SafeTensors back = SafeTensors::load(dir / "m.safetensors");
  EXPECT_EQ(back.read<float>("w", {2, 2}), (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(back.requireMetadata("spec"), R"({"obs":3})");
  EXPECT_EQ(back.source(), (dir / "m.safetensors").string());
  EXPECT_THROW(SafeTensors::load(dir / "missing.safetensors"), InputError);
  std::filesystem::remove_all(dir);
}
