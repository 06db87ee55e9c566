// What `hybridnav plot` draws: training logs and navigation summaries as chart panels.
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "hybridnav/bench/plot.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::bench {
namespace {

constexpr std::size_t kMaxColumns = 256;
constexpr std::size_t kMaxRows = 1'000'000;

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double parseCell(const std::string& cell, const std::string& where) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (r.ec != std::errc() || r.ptr != cell.data() + cell.size() || !std::isfinite(v))
    throw core::InputError(where + ": " + core::quote(cell) + " is not a finite number");
  return v;
}

/// The series of column `name` against `step`, the rows where it is empty left out.
std::optional<Series> columnSeries(const NumericCsv& log, std::size_t step, const std::string& name,
                                   std::size_t colour) {
  const std::optional<std::size_t> c = log.column(name);
  if (!c) return std::nullopt;
  Series s;
  s.label = name;
  s.colour = paletteColour(colour);
  s.markers = false;
  for (const auto& row : log.rows)
    if (!std::isnan(row[*c]) && !std::isnan(row[step])) {
      s.x.push_back(row[step]);
      s.y.push_back(row[*c]);
    }
  if (s.x.empty()) return std::nullopt;
  s.markers = s.x.size() <= 30;
  return s;
}

void addPanel(std::vector<Panel>& panels, const NumericCsv& log, std::size_t step,
              const std::string& title, const std::string& y_label,
              const std::vector<std::string>& names) {
  Panel p;
  p.title = title;
  p.x_label = "environment steps";
  p.y_label = y_label;
  for (const std::string& name : names)
    if (auto s = columnSeries(log, step, name, p.series.size())) p.series.push_back(*s);
  if (!p.series.empty()) panels.push_back(std::move(p));
}

}  // namespace

std::optional<std::size_t> NumericCsv::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return k;
  return std::nullopt;
}

NumericCsv readNumericCsv(const std::filesystem::path& path) {
  std::stringstream in(core::readFile(path));
  NumericCsv csv;
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw core::InputError(path.string() + ": empty file, expected a header row");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  csv.columns = splitLine(line);
  if (csv.columns.size() > kMaxColumns)
    throw core::InputError(path.string() + ": more than " + std::to_string(kMaxColumns) +
                           " columns");
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (csv.rows.size() == kMaxRows)
      throw core::InputError(path.string() + ": more than " + std::to_string(kMaxRows) + " rows");
    const std::vector<std::string> cells = splitLine(line);
    const std::string where = path.string() + ":" + std::to_string(number);
    if (cells.size() != csv.columns.size())
      throw core::InputError(where + ": " + std::to_string(cells.size()) +
                             " cells, the header has " + std::to_string(csv.columns.size()));
    std::vector<double> row;
    for (std::size_t k = 0; k < cells.size(); ++k)
      row.push_back(parseCell(cells[k], where + ": column " + core::quote(csv.columns[k])));
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

std::vector<Panel> trainingCurvePanels(const NumericCsv& log, const std::string& title) {
  const std::optional<std::size_t> step = log.column("step");
  if (!step) throw core::InputError(title + ": the log has no 'step' column");
  std::vector<Panel> panels;
  addPanel(panels, log, *step, "return", "mean episode return", {"episode_return", "eval_return"});
  addPanel(panels, log, *step, "outcomes", "fraction of episodes",
           {"success_rate", "eval_success", "collision_rate", "timeout_rate"});
  std::vector<std::string> losses;
  for (const std::string& c : log.columns)
    if (c.size() > 5 && c.compare(c.size() - 5, 5, "_loss") == 0) losses.push_back(c);
  addPanel(panels, log, *step, "losses", "loss", losses);
  if (panels.empty())
    throw core::InputError(title + ": no return, success or loss column with values to draw");
  for (Panel& p : panels) p.title = title + ": " + p.title;
  if (panels.size() > 1) panels[1].y_range = {{0.0, 1.0}};
  return panels;
}

Panel navigationSummaryPanel(const std::vector<MethodRates>& methods, const std::string& title) {
  if (methods.empty()) throw core::InputError(title + ": no navigation summary to draw");
  Panel p;
  p.title = title;
  p.y_label = "fraction of runs";
  p.y_range = {{0.0, 1.25}};  // room above 1 for the legend
  const char* names[] = {"success", "collision", "timeout"};
  const Colour colours[] = {{0.17, 0.63, 0.17}, {0.84, 0.15, 0.16}, {1.0, 0.5, 0.05}};
  for (int k = 0; k < 3; ++k) {
    Series s;
    s.label = names[k];
    s.colour = colours[k];
    s.bars = true;
    s.markers = false;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      s.x.push_back(static_cast<double>(m));
      s.y.push_back(k == 0   ? methods[m].success
                    : k == 1 ? methods[m].collision
                             : methods[m].timeout);
    }
    p.series.push_back(std::move(s));
  }
  for (const MethodRates& m : methods) p.categories.push_back(m.label);
  return p;
}

}  // namespace hybridnav::bench
