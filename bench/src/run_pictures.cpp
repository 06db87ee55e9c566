// Pictures of navigation and exploration runs.
#include "hybridnav/bench/run_pictures.hpp"

#include <string>
#include <vector>

namespace hybridnav::bench {

namespace {

/// The driven trajectory, coloured by the applied forward speed.
void drawDriven(SceneCanvas& canvas, const world::Scene& scene,
                const planning::NavigationResult& result) {
  std::vector<world::Pose2D> poses;
  std::vector<double> speeds;
  for (std::size_t k = 0; k < result.trajectory.size(); ++k) {
    poses.push_back(result.trajectory[k].pose);
    speeds.push_back(k < result.twists.size() ? result.twists[k].v : 0.0);
  }
  canvas.drawTrajectory(poses, speeds, scene.robot.limits.v_max);
}

/// Whether any kept scan has a damaged (zero) beam.
bool anyDeadBeam(const planning::NavigationResult& result) {
  for (const auto& snap : result.scans)
    for (float r : snap.ranges)
      if (r == 0.0f) return true;
  return false;
}

/// The keys every run picture carries: what each mark means, a scale bar and the speed bar.
void drawKeys(SceneCanvas& canvas, const world::Scene& scene,
              const planning::NavigationResult& result, std::vector<LegendEntry> entries,
              bool contacts) {
  using Mark = LegendEntry::Mark;
  if (!result.scans.empty()) entries.push_back({"LiDAR hits", {0.9, 0.4, 0.0}, Mark::Dot});
  if (anyDeadBeam(result)) entries.push_back({"dead beams", {0.85, 0.0, 0.85}, Mark::Line});
  if (contacts) entries.push_back({"collision", {0.9, 0.0, 0.0}, Mark::Cross});
  entries.push_back({"driven, coloured by speed", {0.0, 1.0, 0.0}, Mark::Line});
  canvas.drawLegend(entries);
  canvas.drawScaleBar();
  canvas.drawSpeedColourBar(scene.robot.limits.v_max);
}

}  // namespace

void drawRun(SceneCanvas& canvas, const world::Scene& scene,
             const planning::NavigationResult& result, const compose::RunRow& row) {
  canvas.drawMap();
  // Agents' tracks (thin) and final positions.
  if (!result.agent_tracks.empty() && !result.agent_tracks.front().empty()) {
    const std::size_t n = result.agent_tracks.front().size();
    for (std::size_t a = 0; a < n; ++a) {
      std::vector<world::Vec2> track;
      for (const auto& sample : result.agent_tracks)
        if (a < sample.size()) track.push_back(sample[a].position);
      canvas.drawPolyline(track, {0.3, 0.45, 0.9, 0.5}, 1.0);
    }
    canvas.drawAgents(result.agent_tracks.back(), {0.2, 0.4, 0.9, 0.8});
  }
  for (const auto& snap : result.scans) canvas.drawScan(snap.pose, scene.lidar, snap.ranges);
  std::vector<world::Vec2> path;
  for (const auto& p : result.path) path.push_back(p.position());
  canvas.drawPolyline(path, {0.1, 0.3, 0.9}, 1.5);
  std::vector<world::Vec2> waypoints;
  for (const auto& p : result.waypoints) waypoints.push_back(p.position());
  canvas.drawPoints(waypoints, {0.1, 0.3, 0.9}, 2.0);
  drawDriven(canvas, scene, result);
  canvas.drawStartGoal();
  if (!result.trajectory.empty())
    canvas.drawRobot(result.trajectory.back().pose, scene.robot.footprint, {0.2, 0.2, 0.2});
  canvas.drawMarkers(row.score.contacts, {0.9, 0.0, 0.0});
  std::vector<LegendEntry> entries{{"start", {0.1, 0.65, 0.2}, LegendEntry::Mark::Patch},
                                   {"goal (tolerance)", {0.85, 0.1, 0.1}, LegendEntry::Mark::Ring},
                                   {"global path", {0.1, 0.3, 0.9}, LegendEntry::Mark::Line},
                                   {"waypoints", {0.1, 0.3, 0.9}, LegendEntry::Mark::Dot}};
  if (!result.agent_tracks.empty() && !result.agent_tracks.front().empty())
    entries.push_back({"people / agents", {0.2, 0.4, 0.9, 0.8}, LegendEntry::Mark::Patch});
  drawKeys(canvas, scene, result, entries, !row.score.contacts.empty());
  char caption[200];
  std::snprintf(caption, sizeof caption,
                "%s  run %d  %s  %.1f m  %.1f s  %d collisions  score %.0f", scene.name.c_str(),
                row.run, row.score.goal_reached ? "goal" : "no goal", row.score.distance,
                row.score.time, row.score.collisions, row.score.navigation_score);
  canvas.drawCaption(caption);
}

void drawExploration(SceneCanvas& canvas, const world::Scene& scene,
                     const planning::ExplorationResult& result,
                     std::span<const world::Vec2> contacts) {
  const planning::NavigationResult& nav = result.navigation;
  canvas.drawGrid(result.map ? result.map->grid() : *scene.grid);
  for (const auto& snap : nav.scans) canvas.drawScan(snap.pose, scene.lidar, snap.ranges);
  drawDriven(canvas, scene, nav);
  std::vector<world::Vec2> goals;
  for (const auto& leg : result.legs) goals.push_back(leg.goal);
  canvas.drawPoints(goals, {0.1, 0.3, 0.9}, 4.0);
  if (!nav.trajectory.empty()) {
    canvas.drawRobot(nav.trajectory.front().pose, scene.robot.footprint, {0.1, 0.65, 0.2});
    canvas.drawRobot(nav.trajectory.back().pose, scene.robot.footprint, {0.2, 0.2, 0.2});
  }
  canvas.drawMarkers(contacts, {0.9, 0.0, 0.0});
  drawKeys(canvas, scene, nav,
           {{"start", {0.1, 0.65, 0.2}, LegendEntry::Mark::Patch},
            {"frontier goals", {0.1, 0.3, 0.9}, LegendEntry::Mark::Dot},
            {"unknown", {0.71, 0.71, 0.71}, LegendEntry::Mark::Patch}},
           !contacts.empty());
  char caption[200];
  std::snprintf(caption, sizeof caption, "%s  explored %.1f %%  %zu goals  %.1f s  %s",
                scene.name.c_str(), 100.0 * result.explored_fraction, result.legs.size(),
                nav.trajectory.empty() ? 0.0 : nav.trajectory.back().t,
                result.complete ? "no reachable frontier left" : "stopped early");
  canvas.drawCaption(caption);
}

}  // namespace hybridnav::bench
