#pragma once

#include <string>

namespace hybridnav::cli {

/// \brief The project's version ("0.1.0").
const char* version();
/// \brief The source tree's git revision at build time (12 hex digits, "+dirty" after them when
/// tracked files had changes), "" when it was not built from a git checkout.
const char* gitRevision();
/// \brief "hybridnav 0.1.0 (git 0123456789ab)", or without the parenthesis when the revision
/// is not known: what `hybridnav --version` prints.
std::string versionLine();

}  // namespace hybridnav::cli
