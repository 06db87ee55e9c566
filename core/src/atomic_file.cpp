#include "hybridnav/core/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "hybridnav/core/error.hpp"

namespace hybridnav::core {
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

namespace {

/// What a path that is not a regular file is, for messages.
const char* fileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string readFile(const std::filesystem::path& path, std::uint64_t limit) {
  const std::string where = path.string();
  // Opened first, then fstat on the descriptor: what is checked is what is read. O_NONBLOCK
  // keeps the open of a FIFO without a writer from blocking.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(where + ": cannot open file (" + std::strerror(errno) + ")");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError(where + ": cannot read file (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw InputError(where + ": is " + fileKind(st.st_mode) + ", not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > limit)
    throw InputError(where + ": is too large (" + std::to_string(size) + " bytes, limit " +
                     std::to_string(limit) + ")");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(where + ": cannot read file (" + std::strerror(errno) + ")");
    if (n == 0) break;  // shrank while read: keep what is there
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

}  // namespace hybridnav::core
