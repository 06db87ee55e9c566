#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace hybridnav::world {

/// \brief Bad input: an unreadable or malformed file, a wrong size, a NaN, an unknown name.
///
/// The message names the file, field or value. Expected outcomes (no path, start in
/// collision) are status values, never this exception. The CLI turns it into exit code 2.
/// A message is one line: values from the input are echoed through escaped() or quote().
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief `text` with its control characters written out, so that it stays on one line:
/// newline, carriage return and tab as `\n`, `\r` and `\t`, every other byte below 0x20 and
/// 0x7f as `\xNN`. Other bytes (backslash and UTF-8 included) pass unchanged, so escaping an
/// escaped text changes nothing.
std::string escaped(std::string_view text);

/// \brief escaped(text) between single quotes, for echoing a value in a message.
std::string quote(std::string_view text);

}  // namespace hybridnav::world
