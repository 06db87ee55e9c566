#pragma once

#include <string>
#include <string_view>

namespace hybridnav::world {

/// \brief Throws InputError when the YAML text uses an alias (`*name`), naming the source and
/// the line: hybridnav's files never need one, and a kilobyte of nested aliases expands to a
/// tree too large to walk (a "billion laughs" document). Checked on the parser's events,
/// before any tree is built.
///
/// Then throws InputError when a mapping anywhere in the YAML text repeats a key, naming
/// the source, the line and the key ("scene.yaml:7: duplicate key 'radius' (first on line
/// 3)"). YAML forbids repeated keys, but yaml-cpp keeps both and a lookup finds the first, so
/// the second value would be ignored without a word. Malformed YAML is left to the caller's
/// parser (nothing is thrown for it here).
void requireStrictYaml(std::string_view text, const std::string& source);

}  // namespace hybridnav::world
