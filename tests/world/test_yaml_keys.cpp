#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/yaml_keys.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

std::string errorOf(const std::string& yaml) {
  try {
    requireStrictYaml(yaml, "t.yaml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(YamlKeys, ARepeatedKeyIsNamedWithBothLines) {
  EXPECT_EQ(errorOf("a: 1\nb: 2\na: 3\n"), "t.yaml:3: duplicate key 'a' (first on line 1)");
  // Nested mappings, mappings inside sequences and flow style are all walked.
  EXPECT_EQ(errorOf("robot:\n  radius: 0.2\n  radius: 0.3\n"),
            "t.yaml:3: duplicate key 'radius' (first on line 2)");
  EXPECT_EQ(errorOf("shapes:\n  - {type: box, type: circle}\n"),
            "t.yaml:2: duplicate key 'type' (first on line 2)");
  EXPECT_EQ(errorOf("a: {x: 1}\nb: {x: 1}\nc: [1, 1]\n"), "");  // same keys in other mappings
  EXPECT_EQ(errorOf("a: [unclosed\n"), "");                     // the parser reports that
}

TEST(YamlKeys, ScenesWithARepeatedKeyAreRefused) {
  const std::string scene =
      "generator: {type: random, seed: 1, width: 6, height: 6, resolution: 0.1}\n"
      "time_limit: 30\n"
      "time_limit: 60\n";
  try {
    parseScene(scene, "dup.yaml");
    FAIL() << "a repeated key was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate key 'time_limit'"), std::string::npos)
        << e.what();
  }
}

TEST(StrictYaml, AliasesAreRefusedBeforeAnyTreeIsBuilt) {
  // A "billion laughs" document of about 1 KB: ten levels of ten aliases each expand to 10^10
  // leaves. It must be refused at once, naming the file and the line of the first alias.
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  char prev = 'a';
  for (char c = 'b'; c <= 'k'; ++c, ++prev) {
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", *" : "*") + prev;
    bomb += "]\n";
  }
  try {
    requireStrictYaml(bomb, "bomb.yaml");
    FAIL() << "an alias was accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "bomb.yaml:2: YAML aliases (*name) are not accepted; write the value out");
  }
  // An anchor alone is harmless; plain documents pass.
  EXPECT_NO_THROW(requireStrictYaml("a: &x 1\nb: 2\n", "ok.yaml"));
}

TEST(StrictYaml, ReturnsOnTextThatMakesTheParserRepeatEmptyDocuments) {
  // yaml-cpp 0.7 reads a lone "," as an endless run of empty documents (found by fuzzing:
  // map_server and train_config hung). Only the first document is looked at, as YAML::Load
  // does, so this returns; a second document's alias is not read by anyone.
  EXPECT_NO_THROW(requireStrictYaml(",", "comma.yaml"));
  EXPECT_NO_THROW(requireStrictYaml("a: 1\n,\n", "comma.yaml"));
  EXPECT_NO_THROW(requireStrictYaml("a: 1\n---\nb: *x\n", "two.yaml"));
}
