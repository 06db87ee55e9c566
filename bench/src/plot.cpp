// Line charts with cairo: panels with axes, ticks, titles and legends.
#include "hybridnav/bench/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "chart_support.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::bench {
namespace {

using detail::appendBytes;
using detail::text;
using detail::tickStep;

using core::InputError;

constexpr double kLeft = 62.0, kRight = 16.0, kTop = 34.0, kBottom = 48.0;

std::pair<double, double> dataRange(const Panel& p, bool x_axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : p.series)
    for (double v : x_axis ? s.x : s.y)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-12) return {lo - 0.5, hi + 0.5};
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

std::string tickText(double v, double step) {
  char buf[32];
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  // What rounds to zero prints as 0, never "-0" (ceil of a slightly negative start).
  if (std::abs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;
  if (std::abs(v) >= 1e5)
    std::snprintf(buf, sizeof buf, "%.0fk", v / 1000.0);
  else
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// The panel's bar series, grouped side by side around each x, from `base` up.
template <typename Px, typename Py>
void drawBars(cairo_t* cr, const Panel& p, const Px& px, const Py& py, double base) {
  std::size_t groups = 0;
  for (const Series& s : p.series) groups += s.bars;
  if (groups == 0) return;
  const double slot = 0.8 / static_cast<double>(groups);
  std::size_t g = 0;
  for (const Series& s : p.series) {
    if (!s.bars) continue;
    const double offset = (static_cast<double>(g) - 0.5 * (groups - 1)) * slot;
    cairo_set_source_rgba(cr, s.colour.r, s.colour.g, s.colour.b, s.colour.a);
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double x_left = px(s.x[i] + offset - 0.45 * slot);
      const double x_right = px(s.x[i] + offset + 0.45 * slot);
      const double y_top = py(std::max(s.y[i], base)), y_base = py(base);
      cairo_rectangle(cr, x_left, y_top, x_right - x_left, y_base - y_top);
      cairo_fill(cr);
    }
    ++g;
  }
}

/// The legend of the labelled series, top right inside the axes.
void drawLegend(cairo_t* cr, const Panel& p, double right, double top) {
  double ly = top + 14.0;
  for (const Series& s : p.series) {
    if (s.label.empty()) continue;
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_font_size(cr, 10.0);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.label.c_str(), &e);
    const double lx = right - e.x_advance - 34.0;
    cairo_rectangle(cr, lx - 4.0, ly - 10.0, e.x_advance + 36.0, 14.0);
    cairo_fill(cr);
    cairo_set_source_rgba(cr, s.colour.r, s.colour.g, s.colour.b, s.colour.a);
    if (s.bars) {
      cairo_rectangle(cr, lx + 5.0, ly - 9.0, 12.0, 11.0);
      cairo_fill(cr);
    } else {
      const double dash[] = {4.0, 3.0};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, lx, ly - 3.5);
      cairo_line_to(cr, lx + 22.0, ly - 3.5);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, lx + 27.0, ly, s.label, 0.0, 10.0);
    ly += 15.0;
  }
}

void drawPanel(cairo_t* cr, const Panel& p, double x0, double w, double h) {
  const bool categorical = !p.categories.empty();
  const auto [xl, xh] = categorical ? std::pair<double, double>{-0.5, p.categories.size() - 0.5}
                        : p.x_range ? *p.x_range
                                    : dataRange(p, true);
  const auto [yl, yh] = p.y_range ? *p.y_range : dataRange(p, false);
  const double left = x0 + kLeft, right = x0 + w - kRight, top = kTop, bottom = h - kBottom;
  const auto px = [&](double v) { return left + (v - xl) / (xh - xl) * (right - left); };
  const auto py = [&](double v) { return bottom - (v - yl) / (yh - yl) * (bottom - top); };
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  // Grid and ticks.
  cairo_set_line_width(cr, 1.0);
  if (categorical) {
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    for (std::size_t k = 0; k < p.categories.size(); ++k)
      text(cr, px(static_cast<double>(k)), bottom + 15.0, p.categories[k], 0.5, 10.0);
  }
  for (int axis = categorical ? 1 : 0; axis < 2; ++axis) {
    const double lo = axis == 0 ? xl : yl, hi = axis == 0 ? xh : yh;
    const double step = tickStep(hi - lo);
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      if (axis == 0) {
        cairo_move_to(cr, px(t), top);
        cairo_line_to(cr, px(t), bottom);
      } else {
        cairo_move_to(cr, left, py(t));
        cairo_line_to(cr, right, py(t));
      }
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
      if (axis == 0)
        text(cr, px(t), bottom + 15.0, tickText(t, step), 0.5, 10.0);
      else
        text(cr, left - 5.0, py(t) + 3.5, tickText(t, step), 1.0, 10.0);
    }
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  text(cr, 0.5 * (left + right), 20.0, p.title, 0.5, 13.0);
  text(cr, 0.5 * (left + right), h - 12.0, p.x_label, 0.5, 11.0);
  cairo_save(cr);
  cairo_translate(cr, x0 + 16.0, 0.5 * (top + bottom));  // the label's centre, then upright
  cairo_rotate(cr, -M_PI / 2.0);
  text(cr, 0.0, 0.0, p.y_label, 0.5, 11.0);
  cairo_restore(cr);
  // Series, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  drawBars(cr, p, px, py, std::max(yl, 0.0));
  for (const Series& s : p.series) {
    if (s.bars) continue;
    cairo_set_source_rgba(cr, s.colour.r, s.colour.g, s.colour.b, s.colour.a);
    cairo_set_line_width(cr, 2.0);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (i == 0)
        cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      else
        cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    if (s.markers)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        cairo_arc(cr, px(s.x[i]), py(s.y[i]), 3.0, 0.0, 2.0 * M_PI);
        cairo_fill(cr);
      }
  }
  cairo_restore(cr);
  drawLegend(cr, p, right, top);
}

}  // namespace

Colour paletteColour(std::size_t index) {
  static const Colour kPalette[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                                    {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                    {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}};
  return kPalette[index % (sizeof kPalette / sizeof kPalette[0])];
}

void writeChart(const std::filesystem::path& path, const std::vector<Panel>& panels,
                int panel_width_px, int height_px) {
  if (panels.empty()) throw InputError(path.string() + ": a chart needs at least one panel");
  if (panel_width_px < 160 || panel_width_px > 4000 || height_px < 120 || height_px > 4000 ||
      panels.size() > 16)
    throw InputError(path.string() + ": chart size out of range");
  const double w = panel_width_px, h = height_px;
  const int total_w = static_cast<int>(w * panels.size());
  const bool svg = path.extension() == ".svg";
  std::string bytes;
  cairo_surface_t* surface =
      svg ? cairo_svg_surface_create_for_stream(appendBytes, &bytes, total_w, h)
          : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, total_w, static_cast<int>(h));
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  for (std::size_t k = 0; k < panels.size(); ++k) drawPanel(cr, panels[k], w * k, w, h);
  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (svg) {
    cairo_surface_finish(surface);
    status = cairo_surface_status(surface);
  } else {
    status = cairo_surface_write_to_png_stream(surface, appendBytes, &bytes);
  }
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path.string() +
                     ": cannot encode the chart: " + cairo_status_to_string(status));
  core::writeFileAtomic(path, bytes);
}

}  // namespace hybridnav::bench
