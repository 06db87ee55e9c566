#include "hybridnav/bench/canvas.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "chart_support.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::bench {
namespace {

using world::Vec2;

/// Blue (slow) -> green -> red (fast) for t in [0, 1].
Colour speedColour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  if (t < 0.5) return {0.0, 2.0 * t, 1.0 - 2.0 * t};
  return {2.0 * (t - 0.5), 1.0 - 2.0 * (t - 0.5), 0.0};
}

}  // namespace

struct SceneCanvas::Impl {
  world::Scene scene;
  Vec2 origin;
  double scale = 40.0;  // pixels per metre
  int width = 0, height = 0;
  cairo_surface_t* surface = nullptr;  // recording surface
  cairo_t* cr = nullptr;

  ~Impl() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }

  /// Sets the world-to-pixel transform; paths built afterwards are in world metres.
  void worldFrame() {
    cairo_identity_matrix(cr);
    cairo_translate(cr, 0.0, height);
    cairo_scale(cr, scale, -scale);
    cairo_translate(cr, -origin.x, -origin.y);
  }
  void setColour(Colour c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }
  /// Strokes the current (world) path with a width in pixels.
  void strokePx(double width_px) {
    cairo_identity_matrix(cr);
    cairo_set_line_width(cr, width_px);
    cairo_stroke(cr);
  }
  void circle(Vec2 c, double r) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, c.x, c.y, r, 0.0, 2.0 * world::kPi);
  }
  void box(const world::Box& b) {
    const world::Pose2D pose{b.center.x, b.center.y, b.yaw};
    const Vec2 h = b.half_extents;
    const Vec2 corners[4] = {pose.transform({h.x, h.y}), pose.transform({-h.x, h.y}),
                             pose.transform({-h.x, -h.y}), pose.transform({h.x, -h.y})};
    cairo_move_to(cr, corners[0].x, corners[0].y);
    for (int k = 1; k < 4; ++k) cairo_line_to(cr, corners[k].x, corners[k].y);
    cairo_close_path(cr);
  }

  void replay(cairo_surface_t* target) const {
    cairo_t* out = cairo_create(target);
    cairo_set_source_surface(out, surface, 0.0, 0.0);
    cairo_paint(out);
    cairo_destroy(out);
  }
};

SceneCanvas::SceneCanvas(const world::Scene& scene, double pixels_per_metre, int max_pixels)
    : impl_(std::make_unique<Impl>()) {
  if (!scene.grid)
    throw core::InputError("cannot draw scene " + core::quote(scene.name) + ": no map");
  Impl& m = *impl_;
  m.scene = scene;
  m.origin = scene.grid->origin();
  const Vec2 size = scene.grid->maxCorner() - m.origin;
  m.scale = std::min(pixels_per_metre, max_pixels / std::max(size.x, size.y));
  m.width = std::max(1, static_cast<int>(std::ceil(size.x * m.scale)));
  m.height = std::max(1, static_cast<int>(std::ceil(size.y * m.scale)));
  cairo_rectangle_t extents{0.0, 0.0, static_cast<double>(m.width), static_cast<double>(m.height)};
  m.surface = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &extents);
  m.cr = cairo_create(m.surface);
  cairo_set_source_rgb(m.cr, 1.0, 1.0, 1.0);
  cairo_paint(m.cr);
}

SceneCanvas::~SceneCanvas() = default;
SceneCanvas::SceneCanvas(SceneCanvas&&) noexcept = default;
SceneCanvas& SceneCanvas::operator=(SceneCanvas&&) noexcept = default;

int SceneCanvas::widthPx() const {
  return impl_->width;
}
int SceneCanvas::heightPx() const {
  return impl_->height;
}

void SceneCanvas::drawMap() {
  Impl& m = *impl_;
  drawGrid(*m.scene.grid);
  m.worldFrame();
  for (const world::Shape& shape : m.scene.shapes) {
    if (const auto* c = std::get_if<world::Circle>(&shape))
      m.circle(c->center, c->radius);
    else
      m.box(std::get<world::Box>(shape));
  }
  m.setColour({0.35, 0.25, 0.15});
  cairo_fill(m.cr);
}

void SceneCanvas::drawGrid(const world::OccupancyGrid& grid) {
  Impl& m = *impl_;
  const world::OccupancyGrid& window = *m.scene.grid;
  if (grid.width() != window.width() || grid.height() != window.height())
    throw core::InputError("canvas: the grid to draw is " + std::to_string(grid.width()) + " x " +
                           std::to_string(grid.height()) + " cells, the scene's " +
                           std::to_string(window.width()) + " x " +
                           std::to_string(window.height()));
  // One pixel per cell, image row 0 = top = grid row height - 1.
  cairo_surface_t* cells =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, grid.width(), grid.height());
  cairo_surface_flush(cells);
  unsigned char* data = cairo_image_surface_get_data(cells);
  const int stride = cairo_image_surface_get_stride(cells);
  for (int j = 0; j < grid.height(); ++j) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + (grid.height() - 1 - j) * stride);
    for (int i = 0; i < grid.width(); ++i) {
      switch (grid.at(i, j)) {
        case world::CellState::Free:
          row[i] = 0xFFFFFF;
          break;
        case world::CellState::Occupied:
          row[i] = 0x202020;
          break;
        case world::CellState::Unknown:
          row[i] = 0xB4B4B4;
          break;
      }
    }
  }
  cairo_surface_mark_dirty(cells);
  cairo_save(m.cr);
  cairo_identity_matrix(m.cr);
  const double s = grid.resolution() * m.scale;
  cairo_scale(m.cr, s, s);
  cairo_set_source_surface(m.cr, cells, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(m.cr), CAIRO_FILTER_NEAREST);
  cairo_paint(m.cr);
  cairo_restore(m.cr);
  cairo_surface_destroy(cells);
}

void SceneCanvas::drawStartGoal() {
  Impl& m = *impl_;
  drawRobot(m.scene.start, m.scene.robot.footprint, {0.1, 0.65, 0.2});
  m.worldFrame();
  m.circle(m.scene.goal.position(), m.scene.goal_tolerance);
  m.setColour({0.85, 0.1, 0.1});
  m.strokePx(2.0);
  m.worldFrame();
  m.circle(m.scene.goal.position(), 0.08);
  m.setColour({0.85, 0.1, 0.1});
  cairo_fill(m.cr);
}

void SceneCanvas::drawPolyline(std::span<const Vec2> points, Colour colour, double width_px) {
  if (points.size() < 2) return;
  Impl& m = *impl_;
  m.worldFrame();
  cairo_move_to(m.cr, points[0].x, points[0].y);
  for (std::size_t k = 1; k < points.size(); ++k) cairo_line_to(m.cr, points[k].x, points[k].y);
  m.setColour(colour);
  cairo_set_line_join(m.cr, CAIRO_LINE_JOIN_ROUND);
  m.strokePx(width_px);
}

void SceneCanvas::drawPoints(std::span<const Vec2> points, Colour colour, double radius_px) {
  Impl& m = *impl_;
  m.worldFrame();
  for (const Vec2& p : points) m.circle(p, radius_px / m.scale);
  m.setColour(colour);
  cairo_fill(m.cr);
}

void SceneCanvas::drawTrajectory(std::span<const world::Pose2D> poses,
                                 std::span<const double> speeds, double v_max) {
  Impl& m = *impl_;
  for (std::size_t k = 1; k < poses.size(); ++k) {
    m.worldFrame();
    cairo_move_to(m.cr, poses[k - 1].x, poses[k - 1].y);
    cairo_line_to(m.cr, poses[k].x, poses[k].y);
    const double v = k < speeds.size() ? speeds[k] : 0.0;
    m.setColour(speedColour(v_max > 0.0 ? std::abs(v) / v_max : 0.0));
    cairo_set_line_cap(m.cr, CAIRO_LINE_CAP_ROUND);
    m.strokePx(3.0);
  }
}

void SceneCanvas::drawScan(const world::Pose2D& robot, const world::LidarSpec& spec,
                           std::span<const float> ranges) {
  Impl& m = *impl_;
  const world::Pose2D sensor = {robot.transform(spec.mount.position()).x,
                                robot.transform(spec.mount.position()).y,
                                robot.theta + spec.mount.theta};
  const int n = std::min<int>(spec.beams, static_cast<int>(ranges.size()));
  m.worldFrame();
  for (int k = 0; k < n; ++k) {
    if (ranges[k] <= 0.0f) continue;
    const double a = sensor.theta + spec.beamAngle(k);
    cairo_move_to(m.cr, sensor.x, sensor.y);
    cairo_line_to(m.cr, sensor.x + ranges[k] * std::cos(a), sensor.y + ranges[k] * std::sin(a));
  }
  m.setColour({1.0, 0.55, 0.0, 0.25});
  m.strokePx(1.0);
  m.worldFrame();
  for (int k = 0; k < n; ++k) {
    if (ranges[k] <= 0.0f || ranges[k] >= spec.max_range) continue;
    const double a = sensor.theta + spec.beamAngle(k);
    m.circle({sensor.x + ranges[k] * std::cos(a), sensor.y + ranges[k] * std::sin(a)},
             1.5 / m.scale);
  }
  m.setColour({0.9, 0.4, 0.0});
  cairo_fill(m.cr);
  // Damaged beams: a magenta stub of fixed length so dead sectors stand out.
  const double stub = 25.0 / m.scale;
  m.worldFrame();
  for (int k = 0; k < n; ++k) {
    if (ranges[k] > 0.0f) continue;
    const double a = sensor.theta + spec.beamAngle(k);
    cairo_move_to(m.cr, sensor.x, sensor.y);
    cairo_line_to(m.cr, sensor.x + stub * std::cos(a), sensor.y + stub * std::sin(a));
  }
  m.setColour({0.85, 0.0, 0.85, 0.8});
  m.strokePx(2.0);
}

void SceneCanvas::drawRobot(const world::Pose2D& pose, const world::Footprint& footprint,
                            Colour colour) {
  Impl& m = *impl_;
  m.worldFrame();
  if (footprint.kind == world::Footprint::Kind::Circle) {
    m.circle(pose.position(), footprint.radius);
  } else {
    m.box({pose.position(), {0.5 * footprint.length, 0.5 * footprint.width}, pose.theta});
  }
  m.setColour({colour.r, colour.g, colour.b, 0.35});
  cairo_fill_preserve(m.cr);
  m.setColour(colour);
  m.strokePx(1.5);
  m.worldFrame();
  const Vec2 tip = pose.transform({footprint.boundingRadius() * 1.6, 0.0});
  cairo_move_to(m.cr, pose.x, pose.y);
  cairo_line_to(m.cr, tip.x, tip.y);
  m.setColour(colour);
  m.strokePx(2.0);
}

void SceneCanvas::drawAgents(std::span<const world::AgentState> agents, Colour colour) {
  Impl& m = *impl_;
  m.worldFrame();
  for (const auto& a : agents) m.circle(a.position, a.radius);
  m.setColour(colour);
  cairo_fill(m.cr);
}

void SceneCanvas::drawMarkers(std::span<const Vec2> points, Colour colour, double size_px) {
  Impl& m = *impl_;
  const double h = 0.5 * size_px / m.scale;
  m.worldFrame();
  for (const Vec2& p : points) {
    cairo_move_to(m.cr, p.x - h, p.y - h);
    cairo_line_to(m.cr, p.x + h, p.y + h);
    cairo_move_to(m.cr, p.x - h, p.y + h);
    cairo_line_to(m.cr, p.x + h, p.y - h);
  }
  m.setColour(colour);
  m.strokePx(2.5);
}

void SceneCanvas::drawCaption(const std::string& text) {
  Impl& m = *impl_;
  cairo_identity_matrix(m.cr);
  cairo_select_font_face(m.cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(m.cr, 14.0);
  cairo_text_extents_t ext;
  cairo_text_extents(m.cr, text.c_str(), &ext);
  if (ext.x_advance > m.width - 16.0) {  // shrink to fit a narrow picture
    cairo_set_font_size(m.cr, std::max(7.0, 14.0 * (m.width - 16.0) / ext.x_advance));
    cairo_text_extents(m.cr, text.c_str(), &ext);
  }
  cairo_rectangle(m.cr, 4.0, 4.0, ext.x_advance + 8.0, 20.0);
  cairo_set_source_rgba(m.cr, 1.0, 1.0, 1.0, 0.8);
  cairo_fill(m.cr);
  cairo_move_to(m.cr, 8.0, 19.0);
  cairo_set_source_rgb(m.cr, 0.0, 0.0, 0.0);
  cairo_show_text(m.cr, text.c_str());
}

double SceneCanvas::scaleBarLength(double max_length) {
  if (!(max_length > 0.0)) return 0.0;
  const double decade = std::pow(10.0, std::floor(std::log10(max_length)));
  for (const double f : {5.0, 2.0, 1.0})
    if (f * decade <= max_length) return f * decade;
  return decade;
}

namespace {

/// A white, framed box behind a key (pixel coordinates).
void keyBox(cairo_t* cr, double x, double y, double w, double h) {
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void keyText(cairo_t* cr, double x, double y, const std::string& s, double align_x) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.x_advance, y);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_show_text(cr, s.c_str());
}

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g m", v);
  return buf;
}

}  // namespace

double SceneCanvas::drawScaleBar() {
  Impl& m = *impl_;
  const double length = scaleBarLength(0.2 * m.width / m.scale);
  if (length <= 0.0) return 0.0;
  const double px = length * m.scale;
  cairo_t* cr = m.cr;
  cairo_identity_matrix(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  const double x1 = m.width - 14.0, x0 = x1 - px, y = m.height - 12.0;
  keyBox(cr, x0 - 8.0, y - 24.0, px + 16.0, 30.0);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_rectangle(cr, x0, y - 4.0, px, 4.0);
  cairo_fill(cr);
  keyText(cr, 0.5 * (x0 + x1), y - 9.0, metres(length), 0.5);
  return length;
}

void SceneCanvas::drawSpeedColourBar(double v_max) {
  Impl& m = *impl_;
  cairo_t* cr = m.cr;
  cairo_identity_matrix(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  const double w = std::min(140.0, 0.3 * m.width), x1 = m.width - 14.0, x0 = x1 - w, y = 46.0;
  keyBox(cr, x0 - 8.0, y - 14.0, w + 16.0, 44.0);
  cairo_pattern_t* ramp = cairo_pattern_create_linear(x0, 0.0, x1, 0.0);
  for (const double t : {0.0, 0.5, 1.0}) {  // speedColour is linear between these stops
    const Colour c = speedColour(t);
    cairo_pattern_add_color_stop_rgb(ramp, t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, x0, y, w, 10.0);
  cairo_set_source(cr, ramp);
  cairo_fill(cr);
  cairo_pattern_destroy(ramp);
  keyText(cr, x0 + 0.5 * w, y - 3.0, "speed", 0.5);
  char top[32];
  std::snprintf(top, sizeof top, "%.2g m/s", v_max);
  keyText(cr, x0, y + 24.0, "0", 0.0);
  keyText(cr, x1, y + 24.0, top, 1.0);
}

void SceneCanvas::drawLegend(std::span<const LegendEntry> entries) {
  if (entries.empty()) return;
  Impl& m = *impl_;
  cairo_t* cr = m.cr;
  cairo_identity_matrix(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  double text_w = 0.0;
  for (const LegendEntry& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.label.c_str(), &ext);
    text_w = std::max(text_w, ext.x_advance);
  }
  constexpr double kRow = 16.0;
  const double x0 = 10.0, h = kRow * entries.size() + 8.0, y0 = m.height - 10.0 - h;
  keyBox(cr, x0, y0, text_w + 44.0, h);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const LegendEntry& e = entries[k];
    const double cy = y0 + 4.0 + kRow * (k + 0.5), mx = x0 + 18.0;
    cairo_set_source_rgba(cr, e.colour.r, e.colour.g, e.colour.b, std::max(0.6, e.colour.a));
    cairo_set_line_width(cr, 2.5);
    switch (e.mark) {
      case LegendEntry::Mark::Line:
        cairo_move_to(cr, mx - 10.0, cy);
        cairo_line_to(cr, mx + 10.0, cy);
        cairo_stroke(cr);
        break;
      case LegendEntry::Mark::Dot:
        cairo_new_sub_path(cr);
        cairo_arc(cr, mx, cy, 3.5, 0.0, 2.0 * world::kPi);
        cairo_fill(cr);
        break;
      case LegendEntry::Mark::Cross:
        cairo_move_to(cr, mx - 5.0, cy - 5.0);
        cairo_line_to(cr, mx + 5.0, cy + 5.0);
        cairo_move_to(cr, mx - 5.0, cy + 5.0);
        cairo_line_to(cr, mx + 5.0, cy - 5.0);
        cairo_stroke(cr);
        break;
      case LegendEntry::Mark::Patch:
        cairo_rectangle(cr, mx - 8.0, cy - 5.0, 16.0, 10.0);
        cairo_fill(cr);
        break;
      case LegendEntry::Mark::Ring:
        cairo_new_sub_path(cr);
        cairo_arc(cr, mx, cy, 5.0, 0.0, 2.0 * world::kPi);
        cairo_stroke(cr);
        break;
    }
    keyText(cr, x0 + 34.0, cy + 4.0, e.label, 0.0);
  }
}

void SceneCanvas::writePng(const std::filesystem::path& path) const {
  cairo_surface_t* image =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, impl_->width, impl_->height);
  impl_->replay(image);
  std::string bytes;
  const cairo_status_t status =
      cairo_surface_write_to_png_stream(image, detail::appendBytes, &bytes);
  cairo_surface_destroy(image);
  if (status != CAIRO_STATUS_SUCCESS)
    throw core::InputError(path.string() +
                           ": cannot encode PNG: " + cairo_status_to_string(status));
  core::writeFileAtomic(path, bytes);
}

void SceneCanvas::writeSvg(const std::filesystem::path& path) const {
  std::string bytes;
  cairo_surface_t* svg =
      cairo_svg_surface_create_for_stream(detail::appendBytes, &bytes, impl_->width, impl_->height);
  impl_->replay(svg);
  cairo_surface_finish(svg);
  const cairo_status_t status = cairo_surface_status(svg);
  cairo_surface_destroy(svg);
  if (status != CAIRO_STATUS_SUCCESS)
    throw core::InputError(path.string() +
                           ": cannot encode SVG: " + cairo_status_to_string(status));
  core::writeFileAtomic(path, bytes);
}

}  // namespace hybridnav::bench
