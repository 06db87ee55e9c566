#pragma once

#include <string>
#include <string_view>

namespace hybridnav::world {

/// \brief Throws InputError when a mapping anywhere in the YAML text repeats a key, naming
/// the source, the line and the key ("scene.yaml:7: duplicate key 'radius' (first on line
/// 3)"). YAML forbids repeated keys, but yaml-cpp keeps both and a lookup finds the first, so
/// the second value would be ignored without a word. Malformed YAML is left to the caller's
/// parser (nothing is thrown for it here).
void requireUniqueYamlKeys(std::string_view text, const std::string& source);

}  // namespace hybridnav::world
