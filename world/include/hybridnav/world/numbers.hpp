#pragma once

#include <optional>
#include <string_view>

namespace hybridnav::world {

/// \brief The one number grammar of every option and file field: an optional sign, decimal
/// digits with an optional fraction, an optional exponent (`[+-]?(d+(.d*)?|.d+)([eE][+-]?d+)?`).
/// No surrounding spaces, no hexadecimal, no `inf` or `nan`; a value beyond double's range is
/// refused too. Returns nullopt for anything else.
std::optional<double> parseDecimal(std::string_view text);

}  // namespace hybridnav::world
