// The version and git revision (generated/hybridnav_revision.h, rewritten at each build when
// the revision changed).
#include "hybridnav/cli/version.hpp"

#include "hybridnav_revision.h"

namespace hybridnav::cli {

const char* version() {
  return HYBRIDNAV_VERSION;
}

const char* gitRevision() {
  return HYBRIDNAV_GIT_REVISION;
}

std::string versionLine() {
  std::string line = std::string("hybridnav ") + version();
  if (*gitRevision()) line += std::string(" (git ") + gitRevision() + ")";
  return line;
}

}  // namespace hybridnav::cli
