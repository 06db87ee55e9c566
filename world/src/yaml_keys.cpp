// Repeated mapping keys in YAML documents.
#include "hybridnav/world/yaml_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <map>

#include "hybridnav/world/error.hpp"

namespace hybridnav::world {
namespace {

void walk(const YAML::Node& node, const std::string& source, int depth) {
  if (depth > 256) return;  // yaml-cpp's own depth limit comes first; nothing deeper is read
  if (node.IsSequence()) {
    for (const auto& item : node) walk(item, source, depth + 1);
  } else if (node.IsMap()) {
    std::map<std::string, int> seen;  // key -> line
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) {
        const int line = kv.first.Mark().line + 1;
        const auto [at, inserted] = seen.emplace(kv.first.Scalar(), line);
        if (!inserted)
          throw InputError(source + ":" + std::to_string(line) + ": duplicate key " +
                           quote(kv.first.Scalar()) + " (first on line " +
                           std::to_string(at->second) + ")");
      }
      walk(kv.second, source, depth + 1);
    }
  }
}

}  // namespace

void requireUniqueYamlKeys(std::string_view text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception&) {
    return;
  }
  walk(root, source, 0);
}

}  // namespace hybridnav::world
