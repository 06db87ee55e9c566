// Repeated mapping keys in YAML documents.
#include "hybridnav/world/yaml_keys.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>

#include "hybridnav/core/error.hpp"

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
          throw core::InputError(source + ":" + std::to_string(line) + ": duplicate key " +
                                 core::quote(kv.first.Scalar()) + " (first on line " +
                                 std::to_string(at->second) + ")");
      }
      walk(kv.second, source, depth + 1);
    }
  }
}

/// Parser events that throw at the first alias; everything else is ignored.
class AliasRefuser final : public YAML::EventHandler {
 public:
  explicit AliasRefuser(const std::string& source) : source_(source) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw core::InputError(source_ + ":" + std::to_string(mark.line + 1) +
                           ": YAML aliases (*name) are not accepted; write the value out");
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  const std::string& source_;
};

void refuseAliases(std::string_view text, const std::string& source) {
  std::istringstream in{std::string(text)};
  AliasRefuser refuser(source);
  try {
    // The first document only: it is all YAML::Load reads, and yaml-cpp 0.7's parser hands out
    // empty documents without end after some malformed text (a lone ",").
    YAML::Parser parser(in);
    parser.HandleNextDocument(refuser);
  } catch (const YAML::Exception&) {
    // Malformed YAML is the caller's parser's to report.
  }
}

}  // namespace

void requireStrictYaml(std::string_view text, const std::string& source) {
  refuseAliases(text, source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception&) {
    return;
  }
  walk(root, source, 0);
}

}  // namespace hybridnav::world
