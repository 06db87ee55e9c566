#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybridnav/bench/canvas.hpp"

namespace hybridnav::bench {

/// \brief One line of a chart: points (x, y), drawn in order.
struct Series {
  std::string label;
  std::vector<double> x, y;
  Colour colour{0.1, 0.3, 0.8};
  bool dashed = false;  ///< a reference line
  bool markers = true;  ///< a dot at every point
};

/// \brief One panel of a chart: axes with ticks, a title, a legend.
struct Panel {
  std::string title;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> x_range, y_range;  ///< default: the data's, padded
};

/// \brief Panels side by side in one picture (PNG, or SVG when the path ends in .svg),
/// written atomically. Each panel has its axes, tick labels, title and a legend; series
/// without points are listed in the legend only. InputError when nothing can be drawn (no
/// panel) or a size is out of range.
void writeChart(const std::filesystem::path& path, const std::vector<Panel>& panels,
                int panel_width_px = 480, int height_px = 360);

/// \brief A colour of a small qualitative palette (index taken modulo its size).
Colour paletteColour(std::size_t index);

}  // namespace hybridnav::bench
