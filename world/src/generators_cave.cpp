// BARN-like cave generator: cellular automaton on a coarse lattice (Perille et al. 2020).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "generators_internal.hpp"

namespace hybridnav::world::detail {
namespace {

struct Lattice {
  int nx, ny;
  std::vector<std::uint8_t> cells;  // 1 = occupied, row-major
  std::uint8_t at(int i, int j) const {
    return i < 0 || j < 0 || i >= nx || j >= ny ? 1 : cells[static_cast<std::size_t>(j * nx + i)];
  }
  bool ring(int i, int j) const { return i == 0 || j == 0 || i == nx - 1 || j == ny - 1; }
};

/// One smoothing pass; false when it changed nothing (a fixed point: later passes would not).
bool smooth(Lattice& lattice, int birth, int death) {
  std::vector<std::uint8_t> next = lattice.cells;
  for (int j = 0; j < lattice.ny; ++j) {
    for (int i = 0; i < lattice.nx; ++i) {
      if (lattice.ring(i, j)) continue;
      int n = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (di != 0 || dj != 0) n += lattice.at(i + di, j + dj);
      auto& cell = next[static_cast<std::size_t>(j * lattice.nx + i)];
      if (n >= birth)
        cell = 1;
      else if (n < death)
        cell = 0;
    }
  }
  const bool changed = next != lattice.cells;
  lattice.cells = std::move(next);
  return changed;
}

}  // namespace

OccupancyGrid drawCave(const CaveConfig& config, core::Rng& rng) {
  Lattice lattice{config.cells_x, config.cells_y, {}};
  lattice.cells.resize(static_cast<std::size_t>(config.cells_x * config.cells_y));
  for (int j = 0; j < lattice.ny; ++j)
    for (int i = 0; i < lattice.nx; ++i)
      lattice.cells[static_cast<std::size_t>(j * lattice.nx + i)] =
          lattice.ring(i, j) || rng.bernoulli(config.fill) ? 1 : 0;
  for (int k = 0; k < config.smoothing_iterations; ++k)
    if (!smooth(lattice, config.birth_threshold, config.death_threshold)) break;

  const double res = config.resolution, cs = config.cell_size;
  OccupancyGrid grid(toCells(config.cells_x * cs, res), toCells(config.cells_y * cs, res), res);
  for (int j = 0; j < grid.height(); ++j) {
    const int cj = std::min(lattice.ny - 1, static_cast<int>(std::floor((j + 0.5) * res / cs)));
    for (int i = 0; i < grid.width(); ++i) {
      const int ci = std::min(lattice.nx - 1, static_cast<int>(std::floor((i + 0.5) * res / cs)));
      if (lattice.at(ci, cj)) grid.set(i, j, CellState::Occupied);
    }
  }
  return grid;
}

}  // namespace hybridnav::world::detail
