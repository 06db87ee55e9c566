#pragma once

#include <stdexcept>
#include <string>

namespace hybridnav::world {

/// \brief Bad input: an unreadable or malformed file, a wrong size, a NaN, an unknown name.
///
/// The message names the file, field or value. Expected outcomes (no path, start in
/// collision) are status values, never this exception. The CLI turns it into exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hybridnav::world
