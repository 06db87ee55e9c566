#include <gtest/gtest.h>

#include <string>

#include "hybridnav/world/error.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/yaml_keys.hpp"

using namespace hybridnav::world;

namespace {

std::string errorOf(const std::string& yaml) {
  try {
    requireUniqueYamlKeys(yaml, "t.yaml");
  } catch (const InputError& e) {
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
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate key 'time_limit'"), std::string::npos)
        << e.what();
  }
}
