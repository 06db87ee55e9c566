#include "hybridnav/world/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "hybridnav/world/error.hpp"

namespace hybridnav::world {
namespace {

constexpr std::string_view kTmp = ".tmp";
constexpr std::string_view kJournal = "-journal";

/// The writer's process id when `file` is `.<name>.tmp<pid>[-journal]`.
std::optional<long> temporaryOwner(std::string_view file, std::string_view name) {
  if (file.size() < 1 + name.size() + kTmp.size() + 1 || file.front() != '.') return std::nullopt;
  file.remove_prefix(1);
  if (file.substr(0, name.size()) != name) return std::nullopt;
  file.remove_prefix(name.size());
  if (file.substr(0, kTmp.size()) != kTmp) return std::nullopt;
  file.remove_prefix(kTmp.size());
  if (file.ends_with(kJournal)) file.remove_suffix(kJournal.size());
  long pid = 0;
  const auto [end, ec] = std::from_chars(file.data(), file.data() + file.size(), pid);
  if (ec != std::errc() || end != file.data() + file.size() || pid <= 0) return std::nullopt;
  return pid;
}

bool processRuns(long pid) {
  if (pid == static_cast<long>(getpid())) return true;
  if (pid > static_cast<long>(std::numeric_limits<pid_t>::max())) return false;
  return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

std::filesystem::path temporaryPath(const std::filesystem::path& path) {
  std::string name = ".";
  name += path.filename().string();
  name += kTmp;
  name += std::to_string(getpid());
  return path.parent_path() / name;
}

std::size_t removeStaleTemporaries(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string name = path.filename().string();
  if (name.empty()) return 0;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::size_t removed = 0;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    const auto pid = temporaryOwner(file, name);
    const bool legacy = file == name + std::string(kTmp);
    if ((!pid || processRuns(*pid)) && !legacy) continue;
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    std::error_code rm_ec;
    if (fs::remove(it->path(), rm_ec)) ++removed;
  }
  return removed;
}

void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  removeStaleTemporaries(path);
  const fs::path tmp = temporaryPath(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write " + tmp.string());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw InputError("write failed: " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError("cannot rename " + tmp.string() + " to " + path.string());
  }
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace hybridnav::world
