#pragma once

#include <filesystem>
#include <string_view>

namespace hybridnav::world {

/// \brief Writes bytes to `path` atomically: a temporary file in the same folder, flushed,
/// then renamed over the target. A crash never leaves a truncated file behind.
/// Throws InputError naming the path when the folder is not writable.
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

/// \brief Reads a whole file; throws InputError naming the path when it cannot be read.
std::string readFile(const std::filesystem::path& path);

}  // namespace hybridnav::world
