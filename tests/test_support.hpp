#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace hybridnav::test {

/// \brief Path inside ../shared/data. Tests that need it skip when it is absent:
/// `if (!std::filesystem::exists(p)) GTEST_SKIP() << "no shared data at " << p;`
inline std::filesystem::path sharedData(const std::string& relative) {
  return std::filesystem::path(HYBRIDNAV_SHARED_DATA) / relative;
}

/// \brief Path inside the repository's source tree.
inline std::filesystem::path sourcePath(const std::string& relative) {
  return std::filesystem::path(HYBRIDNAV_SOURCE_DIR) / relative;
}

}  // namespace hybridnav::test
