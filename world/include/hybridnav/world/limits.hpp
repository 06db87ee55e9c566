#pragma once

#include <cstddef>

/// Upper bounds on the sizes, counts and iteration numbers that reach the world module from
/// files and options. Each is checked before anything is allocated or looped over; a value
/// beyond one is an InputError naming the field and the limit. They are generous for real
/// maps and scenes and keep memory and time of any single input within a few GB and minutes.
namespace hybridnav::world {

/// \brief Cells of any occupancy grid (loaded, generated, rasterised): 2^28.
inline constexpr std::size_t kMaxGridCells = std::size_t{1} << 28;
/// \brief Cells along either side of a grid read from a file (PGM, MovingAI): 2^20.
inline constexpr int kMaxGridSide = 1 << 20;
/// \brief Cells of a grid drawn by a scene generator (25 million: 25 MB of cells).
inline constexpr double kMaxGeneratedGridCells = 25e6;
/// \brief Elements of a .npy array.
inline constexpr std::size_t kMaxNpyElements = std::size_t{1} << 26;

/// \brief LiDAR beams per scan.
inline constexpr int kMaxLidarBeams = 100'000;
/// \brief Obstacles of one kind a generator places (boxes, circles, pallets, furniture per
/// room, rooms per side).
inline constexpr int kMaxGeneratorCount = 100'000;
/// \brief Static shapes listed in a scene file.
inline constexpr std::size_t kMaxShapes = 100'000;
/// \brief Moving agents of a scene, from its file or its generator.
inline constexpr int kMaxAgents = 1'000;
/// \brief Map draws of a generator before it gives up (placement.max_attempts).
inline constexpr int kMaxGeneratorAttempts = 1'000;
/// \brief Smoothing passes of the cave generator's cellular automaton.
inline constexpr int kMaxSmoothingIterations = 100;

/// \brief Robot bounding radius, inflation radius and clearance margins (m).
inline constexpr double kMaxRobotRadius = 10.0;
/// \brief A scene's time limit (simulated seconds).
inline constexpr double kMaxSceneTimeLimit = 1e6;

}  // namespace hybridnav::world
