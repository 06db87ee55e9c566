#pragma once

#include <filesystem>
#include <vector>

#include "hybridnav/compose/laser_study.hpp"
#include "hybridnav/compose/studies.hpp"

/// The pictures of the studies (compose/studies.hpp, compose/laser_study.hpp).
namespace hybridnav::bench {

/// \brief The study's picture: one panel per scene set, success against the dead fraction,
/// DWA dashed.
void drawRobustness(const std::filesystem::path& path, const compose::RobustnessConfig& config,
                    const std::vector<compose::RobustnessLine>& lines);

/// \brief The transfer experiment's picture: evaluation success against environment steps of
/// both warehouse runs (from their CSV logs in config.out_dir).
void drawLaserTransfer(const std::filesystem::path& path, const compose::LaserStudyConfig& config,
                       const std::vector<compose::MethodTasks>& methods);

}  // namespace hybridnav::bench
