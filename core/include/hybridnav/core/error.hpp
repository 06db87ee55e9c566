#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hybridnav::core {

/// \brief Bad input: an unreadable or malformed file, a wrong size, a NaN, an unknown name.
///
/// The message names the file, field or value. Expected outcomes (no path, start in
/// collision) are status values, never this exception. The CLI turns it into exit code 2.
/// A message is one line: values from the input are echoed through escaped() or quote().
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief `text` with its control characters written out, so that it stays on one line and
/// valid UTF-8: newline, carriage return and tab as `\n`, `\r` and `\t`, every other byte
/// below 0x20, 0x7f and every byte that is not part of a valid UTF-8 sequence as `\xNN`.
/// Other bytes (backslash and valid UTF-8 included) pass unchanged, so escaping an escaped text
/// changes nothing.
std::string escaped(std::string_view text);

/// \brief Longest echoed value (bytes, after escaping) before quote() cuts it short.
inline constexpr std::size_t kMaxQuotedBytes = 120;

/// \brief escaped(text) between single quotes, for echoing a value in a message; longer than
/// kMaxQuotedBytes, it is cut there (never inside a character or an escape) and ends in "...".
std::string quote(std::string_view text);

}  // namespace hybridnav::core
