#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace hybridnav::core {

/// \brief Writes bytes to `path` atomically: a temporary file in the same folder
/// (temporaryPath), flushed, then renamed over the target. A crash never leaves a truncated
/// file behind. Stale temporaries of `path` go first (removeStaleTemporaries).
/// Throws InputError naming the path when the folder is not writable.
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

/// \brief Largest file readFile reads by default (scenes, maps, configs, logs): 512 MiB, above
/// the largest grid a PGM may hold (kMaxGridCells bytes).
inline constexpr std::uint64_t kMaxReadBytes = std::uint64_t{512} << 20;

/// \brief Reads a whole regular file of at most `limit` bytes. The size is checked (fstat)
/// before anything is read; directories, devices, FIFOs and sockets are refused. Throws
/// InputError naming the path and what it is ("is a directory", "is a character device",
/// "is too large (N bytes, limit L)") or why it cannot be read.
std::string readFile(const std::filesystem::path& path, std::uint64_t limit = kMaxReadBytes);

/// \brief The temporary file this process writes `path` through: `.<name>.tmp<pid>` in the
/// same folder (hidden, and named after the target and the writer's process).
std::filesystem::path temporaryPath(const std::filesystem::path& path);

/// \brief Removes what writers of `path` that were killed left next to it: files in its
/// folder named `.<name>.tmp<pid>` or `.<name>.tmp<pid>-journal` (SQLite's rollback journal
/// of such a file) whose process no longer runs, and `<name>.tmp` (the temporary of earlier
/// versions). Nothing else is touched, nor the temporaries of a live writer. Returns how many
/// files were removed; never throws.
std::size_t removeStaleTemporaries(const std::filesystem::path& path);

}  // namespace hybridnav::core
