// Pictures of a planning benchmark with cairo: box plots, success bars, a per-world strip.
#include "hybridnav/bench/plan_plots.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "chart_support.hpp"
#include "hybridnav/bench/plot.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::bench {
namespace {

using detail::appendBytes;
using detail::text;
using detail::tickStep;

constexpr double kPanelWidth = kPlanPictureWidth / 3.0;
constexpr double kLeft = 62.0, kRight = 14.0, kTop = 34.0, kBottom = 70.0;

std::string number(double v, double step) {
  char buf[32];
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(digits, 0, 6), std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

/// A value axis: v -> pixel row, linear or log10, with tick labels.
struct Axis {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  double top = 0.0, bottom = 1.0;
  double t(double v) const { return log ? std::log10(v) : v; }
  double py(double v) const { return bottom - (t(v) - lo) / (hi - lo) * (bottom - top); }
};

Axis axisFor(const std::vector<std::vector<double>>& groups, bool allow_log, double top,
             double bottom) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& g : groups)
    for (double v : g) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  Axis a;
  a.top = top;
  a.bottom = bottom;
  if (!std::isfinite(lo)) return a;
  a.log = allow_log && lo > 0.0 && hi / lo > 100.0;
  a.lo = a.t(lo);
  a.hi = a.t(hi);
  if (a.hi - a.lo < 1e-9) {
    a.lo -= a.log ? 0.5 : std::max(0.05 * std::abs(a.lo), 0.01);
    a.hi += a.log ? 0.5 : std::max(0.05 * std::abs(a.hi), 0.01);
  }
  const double pad = 0.06 * (a.hi - a.lo);
  a.lo -= pad;
  a.hi += pad;
  return a;
}

/// Frame, horizontal grid with tick labels, title, y label and the planner names below.
void drawFrame(cairo_t* cr, double x0, const Axis& a, const std::string& title,
               const std::string& y_label, const std::vector<std::string>& names) {
  const double left = x0 + kLeft, right = x0 + kPanelWidth - kRight;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_line_width(cr, 1.0);
  const double step = a.log ? 1.0 : tickStep(a.hi - a.lo);
  for (double t = std::ceil(a.lo / step) * step; t <= a.hi + 1e-9 * step; t += step) {
    const double y = a.bottom - (t - a.lo) / (a.hi - a.lo) * (a.bottom - a.top);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, y);
    cairo_line_to(cr, right, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    std::string label = a.log ? number(std::pow(10.0, t), std::pow(10.0, t)) : number(t, step);
    text(cr, left - 5.0, y + 3.5, label, 1.0, 10.0);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, left, a.top, right - left, a.bottom - a.top);
  cairo_stroke(cr);
  text(cr, 0.5 * (left + right), 20.0, title, 0.5, 13.0);
  cairo_save(cr);
  cairo_translate(cr, x0 + 18.0, 0.5 * (a.top + a.bottom));
  cairo_rotate(cr, -M_PI / 2.0);
  text(cr, 0.0, 0.0, y_label, 0.5, 11.0);
  cairo_restore(cr);
  const double slot = (right - left) / static_cast<double>(names.size());
  for (std::size_t p = 0; p < names.size(); ++p) {
    cairo_save(cr);
    cairo_move_to(cr, left + (p + 0.5) * slot + 3.0, a.bottom + 10.0);
    cairo_rotate(cr, -M_PI / 6.0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_text_extents_t e;
    cairo_set_font_size(cr, 10.0);
    cairo_text_extents(cr, names[p].c_str(), &e);
    cairo_rel_move_to(cr, -e.x_advance, 0.0);
    cairo_show_text(cr, names[p].c_str());
    cairo_restore(cr);
  }
}

/// One box plot per group (planner), in its palette colour; empty groups are left blank.
void drawBoxes(cairo_t* cr, double x0, const std::vector<std::vector<double>>& groups,
               const std::vector<std::string>& names, const std::string& title,
               const std::string& y_label, bool allow_log, double height) {
  const Axis a = axisFor(groups, allow_log, kTop, height - kBottom);
  drawFrame(cr, x0, a, title, y_label, names);
  const double left = x0 + kLeft, right = x0 + kPanelWidth - kRight;
  const double slot = (right - left) / static_cast<double>(groups.size());
  for (std::size_t p = 0; p < groups.size(); ++p) {
    const auto& g = groups[p];
    if (g.empty()) {
      cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
      text(cr, left + (p + 0.5) * slot, 0.5 * (a.top + a.bottom), "none", 0.5, 10.0);
      continue;
    }
    const double q1 = quantile(g, 0.25), q2 = quantile(g, 0.5), q3 = quantile(g, 0.75);
    const double iqr = q3 - q1;
    double lo = q2, hi = q2;
    for (double v : g) {
      if (v >= q1 - 1.5 * iqr) lo = std::min(lo, v);
      if (v <= q3 + 1.5 * iqr) hi = std::max(hi, v);
    }
    const Colour c = paletteColour(p);
    const double cx = left + (p + 0.5) * slot, half = std::min(0.3 * slot, 40.0);
    cairo_set_line_width(cr, 1.5);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_move_to(cr, cx, a.py(lo));
    cairo_line_to(cr, cx, a.py(q1));
    cairo_move_to(cr, cx, a.py(q3));
    cairo_line_to(cr, cx, a.py(hi));
    cairo_move_to(cr, cx - 0.5 * half, a.py(lo));
    cairo_line_to(cr, cx + 0.5 * half, a.py(lo));
    cairo_move_to(cr, cx - 0.5 * half, a.py(hi));
    cairo_line_to(cr, cx + 0.5 * half, a.py(hi));
    cairo_stroke(cr);
    const double box_top = a.py(q3), box_h = std::max(a.py(q1) - box_top, 1.0);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.35);
    cairo_rectangle(cr, cx - half, box_top, 2.0 * half, box_h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, cx - half, a.py(q2));
    cairo_line_to(cr, cx + half, a.py(q2));
    cairo_stroke(cr);
    for (double v : g)
      if (v < lo || v > hi) {
        cairo_arc(cr, cx, a.py(v), 2.0, 0.0, 2.0 * M_PI);
        cairo_fill(cr);
      }
  }
}

void drawSuccessBars(cairo_t* cr, double x0, const PlanBenchResult& result, double height) {
  std::vector<std::string> names;
  for (const auto& s : result.summaries) names.push_back(s.planner);
  Axis a;
  a.lo = 0.0;
  a.hi = 105.0;
  a.top = kTop;
  a.bottom = height - kBottom;
  drawFrame(cr, x0, a, "success", "success (%)", names);
  const double left = x0 + kLeft, right = x0 + kPanelWidth - kRight;
  const double slot = (right - left) / static_cast<double>(names.size());
  for (std::size_t p = 0; p < result.summaries.size(); ++p) {
    const auto& s = result.summaries[p];
    const double pct = s.runs ? 100.0 * s.success_rate : 0.0;
    const Colour c = paletteColour(p);
    const double cx = left + (p + 0.5) * slot, half = std::min(0.3 * slot, 40.0);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, cx - half, a.py(pct), 2.0 * half, a.py(0.0) - a.py(pct));
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f%%", pct);
    text(cr, cx, a.py(pct) - 4.0, buf, 0.5, 10.0);
  }
}

/// Red for a failure; for a success green, lighter as the path grows from the world's
/// shortest success (`best`) to 1.1 times it.
Colour cellColour(const PlanRun& r, double best) {
  if (!r.success) return {0.84, 0.19, 0.15};
  const double rel = r.length && best > 0.0 ? *r.length / best : 1.1;
  const double f = std::clamp((rel - 1.0) / 0.1, 0.0, 1.0);
  return {0.0 + 0.7 * f, 0.45 + 0.43 * f, 0.1 + 0.6 * f};
}

void drawWorldStrip(cairo_t* cr, const PlanBenchResult& result, double y0) {
  const std::size_t n = result.scenarios.size(), planners = result.config.planners.size();
  std::vector<std::size_t> order(n);
  for (std::size_t s = 0; s < n; ++s) order[s] = s;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return result.scenarios[a].id < result.scenarios[b].id;
  });
  const double left = 110.0, right = kPlanPictureWidth - 20.0, top = y0 + 40.0, row = 22.0;
  const double cell = (right - left) / static_cast<double>(n);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  text(cr, 0.5 * kPlanPictureWidth, y0 + 20.0,
       "per world: red = failed, green = solved, darker = shorter (dark: the world's shortest "
       "solved path, light: 1.1 x it or longer)",
       0.5, 12.0);
  std::vector<double> best(n, 0.0);
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t p = 0; p < planners; ++p) {
      const PlanRun& r = result.runs[p * n + s];
      if (r.success && r.length && (best[s] == 0.0 || *r.length < best[s])) best[s] = *r.length;
    }
  for (std::size_t p = 0; p < planners; ++p) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, left - 6.0, top + (p + 0.7) * row, result.config.planners[p], 1.0, 10.0);
    for (std::size_t i = 0; i < n; ++i) {
      const Colour c = cellColour(result.runs[p * n + order[i]], best[order[i]]);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, left + i * cell, top + p * row, std::max(cell - 1.0, 0.5), row - 2.0);
      cairo_fill(cr);
    }
  }
  // World ids under the strip, thinned to fit.
  const std::size_t every =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(28.0 / cell)));
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  for (std::size_t i = 0; i < n; i += every)
    text(cr, left + (i + 0.5) * cell, top + planners * row + 12.0,
         std::to_string(result.scenarios[order[i]].id), 0.5, 9.0);
  text(cr, 0.5 * (left + right), top + planners * row + 30.0, "world", 0.5, 11.0);
}

}  // namespace

void writePlanBenchPicture(const PlanBenchResult& result, const std::filesystem::path& path,
                           bool world_strip) {
  const std::size_t n = result.scenarios.size(), planners = result.config.planners.size();
  if (n == 0 || planners == 0 || result.runs.size() != n * planners ||
      result.summaries.size() != planners)
    throw core::InputError(path.string() +
                           ": a benchmark picture needs the runs of every "
                           "planner on every scenario");
  std::vector<std::vector<double>> ratios(planners), times(planners);
  for (const PlanRun& r : result.runs) {
    times[r.planner].push_back(r.time_s);
    if (r.success && r.ratio && std::isfinite(*r.ratio)) ratios[r.planner].push_back(*r.ratio);
  }
  const int height = kPlanPanelsHeight + (world_strip ? planStripHeight(planners) : 0);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kPlanPictureWidth, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  const std::vector<std::string>& names = result.config.planners;
  drawBoxes(cr, 0.0, ratios, names, "length / reference (successes)", "length ratio", false,
            kPlanPanelsHeight);
  drawBoxes(cr, kPanelWidth, times, names, "solve time (all runs)", "time (s)", true,
            kPlanPanelsHeight);
  drawSuccessBars(cr, 2.0 * kPanelWidth, result, kPlanPanelsHeight);
  if (world_strip) drawWorldStrip(cr, result, kPlanPanelsHeight);
  cairo_destroy(cr);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, appendBytes, &bytes);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw core::InputError(path.string() +
                           ": cannot encode the picture: " + cairo_status_to_string(status));
  core::writeFileAtomic(path, bytes);
}

}  // namespace hybridnav::bench
