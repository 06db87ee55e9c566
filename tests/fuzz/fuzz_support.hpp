#pragma once

// Shared by the libFuzzer harnesses: each feeds the fuzzer's bytes to one parser's in-memory
// entry point. core::InputError is the parser's normal answer to bad input; any other
// exception escapes to libFuzzer (reported as a finding), as do crashes, hangs, leaks and
// sanitizer reports.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>

#include "hybridnav/core/error.hpp"

namespace hybridnav::fuzz {

/// \brief The fuzzer's input as text.
inline std::string_view bytesOf(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// \brief Runs `parse`, treating InputError as a rejection.
template <class F>
int rejectingInputErrors(F&& parse) {
  try {
    parse();
  } catch (const core::InputError&) {
  }
  return 0;
}

/// \brief Splits `bytes` at the first `separator`: the part before it and the part after it
/// (empty when the separator is absent).
inline std::pair<std::string_view, std::string_view> splitAt(std::string_view bytes,
                                                             std::string_view separator) {
  const std::size_t at = bytes.find(separator);
  if (at == std::string_view::npos) return {bytes, {}};
  return {bytes.substr(0, at), bytes.substr(at + separator.size())};
}

}  // namespace hybridnav::fuzz
