#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::test {

#if defined(__SANITIZE_ADDRESS__)
#define HYBRIDNAV_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HYBRIDNAV_TEST_SANITIZED 1
#endif
#endif

/// \brief Factor for wall-clock budgets that a test expects to be enough (planner time
/// limits): the AddressSanitizer build runs several times slower than Release.
#ifdef HYBRIDNAV_TEST_SANITIZED
inline constexpr double kTimeScale = 4.0;
#else
inline constexpr double kTimeScale = 1.0;
#endif

/// \brief Path inside ../shared/data. Tests that need it skip when it is absent:
/// `if (!std::filesystem::exists(p)) GTEST_SKIP() << "no shared data at " << p;`
inline std::filesystem::path sharedData(const std::string& relative) {
  return std::filesystem::path(HYBRIDNAV_SHARED_DATA) / relative;
}

/// \brief Path inside the repository's source tree.
inline std::filesystem::path sourcePath(const std::string& relative) {
  return std::filesystem::path(HYBRIDNAV_SOURCE_DIR) / relative;
}

/// \brief A free width x height grid with a one-cell occupied border.
inline std::shared_ptr<world::OccupancyGrid> walledGrid(int width, int height, double resolution) {
  auto grid = std::make_shared<world::OccupancyGrid>(width, height, resolution);
  for (int i = 0; i < width; ++i) {
    grid->set(i, 0, world::CellState::Occupied);
    grid->set(i, height - 1, world::CellState::Occupied);
  }
  for (int j = 0; j < height; ++j) {
    grid->set(0, j, world::CellState::Occupied);
    grid->set(width - 1, j, world::CellState::Occupied);
  }
  return grid;
}

/// \brief Marks column i of the grid occupied over its full height (a wall with no gap).
inline void wallAcross(world::OccupancyGrid& grid, int i) {
  for (int j = 0; j < grid.height(); ++j) grid.set(i, j, world::CellState::Occupied);
}

/// \brief Keeps `n` threads busy with floating-point work while it lives: a busy machine for
/// the tests that check a result does not depend on the load.
class BusyLoad {
 public:
  explicit BusyLoad(int n) {
    for (int k = 0; k < n; ++k)
      threads_.emplace_back([this, k] {
        volatile double x = 1.0 + k;
        while (!stop_.load(std::memory_order_relaxed)) x = std::sqrt(x * x + 1.0);
      });
  }
  BusyLoad(const BusyLoad&) = delete;
  BusyLoad& operator=(const BusyLoad&) = delete;
  ~BusyLoad() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace hybridnav::test
