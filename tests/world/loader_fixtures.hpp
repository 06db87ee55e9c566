#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>

#include "hybridnav/core/error.hpp"

namespace hybridnav::test {

/// \brief A fresh folder under the system temp dir for one test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("hybridnav_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// \brief Writes `bytes` to path()/relative (folders created) and returns the full path.
  std::filesystem::path write(const std::string& relative, std::string_view bytes) const {
    const auto p = path_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// \brief Expects `fn` to throw InputError whose message is one line (no byte below 0x20 or
/// 0x7f) and contains every one of `parts`.
inline void expectOneLineInputError(const std::function<void()>& fn,
                                    std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "expected InputError";
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    for (const char c : msg)
      EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          << "control byte " << int(c) << " in '" << msg << "'";
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
  }
}

/// \brief Expects `fn` to throw InputError whose message contains every one of `parts`.
inline void expectInputError(const std::function<void()>& fn,
                             std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "expected InputError";
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
  }
}

}  // namespace hybridnav::test
