#pragma once

#include <filesystem>
#include <vector>

namespace hybridnav::world {

/// \brief The folders searched for the shipped data (`policies/`, `configs/`, `scenes/`),
/// in order: `$HYBRIDNAV_DATA_DIR` when set; `share/hybridnav` beside the running
/// executable's `bin/` (an installed tree, wherever its prefix is); the install prefix's
/// `share/hybridnav` this library was configured with; and, for programs run from this
/// build tree only, the source tree's `data/`. Folders that do not exist are left out.
std::vector<std::filesystem::path> dataDirs();

/// \brief `path` itself when it exists; otherwise, for a relative path, the first data
/// folder (dataDirs()) holding it, a leading `data/` dropped (so `data/scenes/office_01.yaml`
/// and `scenes/office_01.yaml` both work from anywhere); otherwise `path` unchanged, so that
/// opening it fails with its own name.
std::filesystem::path findDataFile(const std::filesystem::path& path);

}  // namespace hybridnav::world
