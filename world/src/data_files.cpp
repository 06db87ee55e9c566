// Where the shipped policies, configs and scenes are found from any working folder.
#include "hybridnav/world/data_files.hpp"

#include <unistd.h>

#include <cstdlib>
#include <string>
#include <system_error>

namespace hybridnav::world {
namespace {

std::filesystem::path runningExecutable() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe;
}

bool isDirectory(const std::filesystem::path& p) {
  std::error_code ec;
  return !p.empty() && std::filesystem::is_directory(p, ec);
}

/// Whether `path` lies inside `folder` (both absolute, lexically normalised).
bool isInside(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const std::string p = path.lexically_normal().string();
  const std::string f = (folder.lexically_normal() / "").string();
  return p.compare(0, f.size(), f) == 0;
}

}  // namespace

std::vector<std::filesystem::path> dataDirs() {
  std::vector<std::filesystem::path> dirs;
  const auto add = [&](const std::filesystem::path& p) {
    if (isDirectory(p)) dirs.push_back(p);
  };
  if (const char* env = std::getenv("HYBRIDNAV_DATA_DIR"); env && *env) add(env);
  const std::filesystem::path exe = runningExecutable();
  if (!exe.empty()) add(exe.parent_path().parent_path() / "share" / "hybridnav");
#ifdef HYBRIDNAV_INSTALL_DATADIR
  add(HYBRIDNAV_INSTALL_DATADIR);
#endif
#if defined(HYBRIDNAV_BUILD_DIR) && defined(HYBRIDNAV_SOURCE_DATADIR)
  if (!exe.empty() && isInside(exe, HYBRIDNAV_BUILD_DIR)) add(HYBRIDNAV_SOURCE_DATADIR);
#endif
  return dirs;
}

std::filesystem::path findDataFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (path.empty() || std::filesystem::exists(path, ec) || path.is_absolute()) return path;
  std::filesystem::path relative = path;
  if (auto it = path.begin(); it != path.end() && *it == "data") {
    relative.clear();
    for (++it; it != path.end(); ++it) relative /= *it;
  }
  for (const std::filesystem::path& dir : dataDirs())
    if (std::filesystem::is_regular_file(dir / relative, ec)) return dir / relative;
  return path;
}

}  // namespace hybridnav::world
