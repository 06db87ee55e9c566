#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hybridnav/world/agents.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::bench {

/// \brief An RGB colour, components in [0, 1].
struct Colour {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
};

/// \brief A top-down picture of a scene in world coordinates, written as PNG and/or SVG.
///
/// Drawing is recorded once and replayed onto each output, so the PNG and the SVG show the
/// same thing. World x is right and y is up; the picture is flipped accordingly.
/// \brief One row of a picture's legend: a mark in a colour and what it stands for.
struct LegendEntry {
  enum class Mark { Line, Dot, Cross, Patch, Ring };
  std::string label;
  Colour colour;
  Mark mark = Mark::Line;
};

class SceneCanvas {
 public:
  /// \brief A canvas covering the scene's grid at `pixels_per_metre` (capped so the longer
  /// side is at most max_pixels).
  explicit SceneCanvas(const world::Scene& scene, double pixels_per_metre = 40.0,
                       int max_pixels = 2000);
  ~SceneCanvas();
  SceneCanvas(SceneCanvas&&) noexcept;
  SceneCanvas& operator=(SceneCanvas&&) noexcept;

  /// \brief The occupancy grid (free white, occupied black, unknown grey) and static shapes.
  void drawMap();
  /// \brief Another grid over the scene's window (a belief built while driving), same colours.
  void drawGrid(const world::OccupancyGrid& grid);
  /// \brief Start (green) and goal (red, with its tolerance circle) of the scene.
  void drawStartGoal();
  /// \brief A polyline in world coordinates (m), line width in pixels.
  void drawPolyline(std::span<const world::Vec2> points, Colour colour, double width_px = 2.0);
  /// \brief Small dots at points (a path's waypoints).
  void drawPoints(std::span<const world::Vec2> points, Colour colour, double radius_px = 3.0);
  /// \brief The trajectory coloured by speed (blue slow -> red fast), speeds in m/s.
  void drawTrajectory(std::span<const world::Pose2D> poses, std::span<const double> speeds,
                      double v_max);
  /// \brief One LiDAR scan from a robot pose: hits as rays and dots; beams reading 0 (damaged)
  /// drawn as a short magenta stub so the dead sectors are visible.
  void drawScan(const world::Pose2D& robot, const world::LidarSpec& spec,
                std::span<const float> ranges);
  /// \brief The robot footprint at a pose with a heading tick.
  void drawRobot(const world::Pose2D& pose, const world::Footprint& footprint, Colour colour);
  /// \brief Moving agents as discs.
  void drawAgents(std::span<const world::AgentState> agents, Colour colour);
  /// \brief Cross markers (collisions) at points.
  void drawMarkers(std::span<const world::Vec2> points, Colour colour, double size_px = 8.0);
  /// \brief A line of text at the top-left corner.
  void drawCaption(const std::string& text);
  /// \brief The legend, a framed box at the bottom-left corner, one entry per row.
  void drawLegend(std::span<const LegendEntry> entries);
  /// \brief A scale bar at the bottom-right corner: a round length (1, 2 or 5 x 10^k m) of
  /// at most a fifth of the picture's width, labelled in metres. Returns that length.
  double drawScaleBar();
  /// \brief The speed colour bar of drawTrajectory() at the top-right corner: its gradient
  /// from 0 to `v_max` m/s, labelled at both ends.
  void drawSpeedColourBar(double v_max);
  /// \brief The round length drawScaleBar() picks for a width of `max_length` metres.
  static double scaleBarLength(double max_length);

  int widthPx() const;
  int heightPx() const;
  /// \brief Writes the picture as PNG, atomically.
  void writePng(const std::filesystem::path& path) const;
  /// \brief Writes the picture as SVG, atomically.
  void writeSvg(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hybridnav::bench
