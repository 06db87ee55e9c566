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
  bool bars = false;    ///< bars from 0 at each x (grouped beside the panel's other bar series)
};

/// \brief One panel of a chart: axes with ticks, a title, a legend.
struct Panel {
  std::string title;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> x_range, y_range;  ///< default: the data's, padded
  /// \brief A bar chart's x axis: label k at x = k (the range becomes [-0.5, n - 0.5]).
  std::vector<std::string> categories;
};

/// \brief Panels side by side in one picture (PNG, or SVG when the path ends in .svg),
/// written atomically. Each panel has its axes, tick labels, title and a legend; series
/// without points are listed in the legend only. InputError when nothing can be drawn (no
/// panel) or a size is out of range.
void writeChart(const std::filesystem::path& path, const std::vector<Panel>& panels,
                int panel_width_px = 480, int height_px = 360);

/// \brief A CSV of numbers with a header row (the training log `hybridnav train` writes).
struct NumericCsv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  ///< NaN where a cell is empty

  /// \brief Index of a column, or nullopt.
  std::optional<std::size_t> column(const std::string& name) const;
};

/// \brief Reads a numeric CSV: at most 256 columns and 1,000,000 rows; every row as wide as
/// the header. InputError naming the file, line and column on anything else.
NumericCsv readNumericCsv(const std::filesystem::path& path);

/// \brief A training curve against `step`: returns (episode and held-out), success rates and
/// every loss column, one panel each (panels with no such column are left out). InputError
/// when the log has no `step` column or nothing to draw.
std::vector<Panel> trainingCurvePanels(const NumericCsv& log, const std::string& title);

/// \brief One method's navigation summary (navigate --json's "summary").
struct MethodRates {
  std::string label;
  double success = 0.0, collision = 0.0, timeout = 0.0;
};

/// \brief Success, collision and timeout rates side by side per method, as grouped bars.
Panel navigationSummaryPanel(const std::vector<MethodRates>& methods, const std::string& title);

/// \brief A colour of a small qualitative palette (index taken modulo its size).
Colour paletteColour(std::size_t index);

}  // namespace hybridnav::bench
