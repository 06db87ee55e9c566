// `hybridnav soak`: long runs of the simulator and of navigation legs, watching the resident
// memory for growth.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <variant>

#include "commands.hpp"
#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/simulator.hpp"
#include "json.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

/// Resident set size of this process (bytes), from /proc/self/statm.
double residentBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

/// Resident memory over one part of the soak: after its warm-up (the first tenth of the work),
/// the highest sample and the end.
struct MemoryTrace {
  double start = 0.0, warm = 0.0, peak = 0.0, end = 0.0;
  long samples = 0;

  void sample(long done, long total) {
    const double rss = residentBytes();
    if (samples++ == 0) start = rss;
    if (done * 10 <= total) warm = rss;  // the last sample inside the warm-up
    peak = std::max(peak, rss);
    end = rss;
  }
  double growth() const { return end - warm; }
  Json json() const {
    return Json::object()
        .set("start_mib", start / kMiB)
        .set("after_warmup_mib", warm / kMiB)
        .set("peak_mib", peak / kMiB)
        .set("end_mib", end / kMiB)
        .set("growth_mib", growth() / kMiB);
  }
};

struct SimSoak {
  MemoryTrace memory;
  long episodes = 0;
  long collisions = 0;
  double seconds = 0.0;
};

/// Simulator steps (kinematics, moving agents, sweep, scan, corruption) under a seeded random
/// wander. Contacts stop the robot and are counted; an episode ends at the scene's time limit
/// and the next starts with the next seed, redrawing agents and damage.
SimSoak soakSimulator(const world::Scene& scene, const std::string& corruption, long steps,
                      std::uint64_t seed) {
  SimSoak out;
  world::Simulator sim(scene, {.collision_mode = world::CollisionMode::StopAndCount,
                               .corruption = corruption,
                               .end_at_goal = false});
  core::Rng rng(seed);
  std::uint64_t episode = seed;
  sim.reset(episode);
  out.memory.sample(0, steps);
  Progress progress("soak: simulator", steps, "steps");
  const long every = std::max(1L, steps / 1000);
  const auto t0 = std::chrono::steady_clock::now();
  double w = 0.0;
  for (long k = 1; k <= steps; ++k) {
    if (k % 10 == 0) w = rng.uniform(-1.0, 1.0) * scene.robot.limits.w_max;
    const world::StepResult& s = sim.step({scene.robot.limits.v_max, w});
    if (s.done) {
      out.collisions += s.collisions;
      ++out.episodes;
      sim.reset(++episode);
    }
    if (k % every == 0 || k == steps) {
      out.memory.sample(k, steps);
      progress.update(k);
    }
  }
  progress.finish();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

struct LegSoak {
  MemoryTrace memory;
  long reached = 0;
  long sessions = 0;
  long collisions = 0;
  double seconds = 0.0;
};

/// A goal the robot fits at: a random free pose with clearance beyond the footprint.
world::Pose2D freeGoal(const world::Simulator& sim, core::Rng& rng) {
  const world::OccupancyGrid& g = *sim.scene().grid;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const world::Vec2 c =
        g.cellCenter(rng.uniformInt(0, g.width() - 1), rng.uniformInt(0, g.height() - 1));
    const world::Pose2D p{c.x, c.y, rng.uniform(-world::kPi, world::kPi)};
    if (sim.collisionWorld().clearance(p) > 0.2) return p;
  }
  return sim.scene().goal;
}

/// Navigation legs: sessions of `per_session` legs each, one goal after another (global plan,
/// waypoints, local controller, replanning), every session a new simulator episode.
LegSoak soakLegs(world::Scene scene, const std::string& corruption, long legs,
                 const compose::MethodSpec& method, std::uint64_t seed) {
  constexpr long kLegsPerSession = 25;
  constexpr double kLegTimeLimit = 40.0;  // simulated seconds
  LegSoak out;
  scene.time_limit = kLegsPerSession * kLegTimeLimit + 1.0;
  world::Simulator sim(scene, {.collision_mode = world::CollisionMode::StopAndCount,
                               .corruption = corruption,
                               .end_at_goal = false});
  auto planner =
      planning::makePlanner(method.planner, scene.grid, compose::plannerOptions(method, 1));
  compose::ControllerChoice choice = compose::makeController(method, scene);
  planning::LocalController* controller = choice.controller.get();
  const planning::NavigatorConfig config = compose::navigatorConfig(method, choice);
  core::Rng rng(seed);
  out.memory.sample(0, legs);
  Progress progress("soak: navigation", legs, "legs");
  const auto t0 = std::chrono::steady_clock::now();
  for (long done = 0; done < legs;) {
    planning::NavigationSession session(*planner, *controller, config, sim, seed + done);
    ++out.sessions;
    for (long k = 0; k < kLegsPerSession && done < legs && !session.episodeOver(); ++k) {
      const planning::LegOutcome o = session.driveTo(freeGoal(sim, rng), kLegTimeLimit);
      out.reached += o == planning::LegOutcome::Reached;
      ++done;
      if (done % 10 == 0 || done == legs) {
        out.memory.sample(done, legs);
        progress.update(done);
      }
    }
    out.collisions += session.finish().collisions;
  }
  progress.finish();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// The figures of a whole soak, for printing.
struct SoakReport {
  std::string scene;
  long agents = 0;
  std::string corruption;
  long steps = 0, legs = 0;
  double rss_start = 0.0, peak = 0.0, bound_mib = 0.0;
  bool within = false;
  SimSoak sim;
  LegSoak nav;
};

void printJson(const SoakReport& r) {
  std::cout << Json::object()
                   .set("scene", r.scene)
                   .set("corruption", r.corruption)
                   .set("agents", r.agents)
                   .set("rss_start_mib", r.rss_start / kMiB)
                   .set("rss_peak_mib", r.peak / kMiB)
                   .set("rss_end_mib", residentBytes() / kMiB)
                   .set("bound_mib", r.bound_mib)
                   .set("within_bound", r.within)
                   .set("simulator", r.sim.memory.json()
                                         .set("steps", r.steps)
                                         .set("episodes", r.sim.episodes)
                                         .set("collisions", r.sim.collisions)
                                         .set("seconds", r.sim.seconds))
                   .set("navigation", r.nav.memory.json()
                                          .set("legs", r.legs)
                                          .set("reached", r.nav.reached)
                                          .set("sessions", r.nav.sessions)
                                          .set("collisions", r.nav.collisions)
                                          .set("seconds", r.nav.seconds))
                   .report()
            << '\n';
}

void printTable(const SoakReport& r) {
  std::cout << "scene " << r.scene << " (" << r.agents << " moving agents), corruption "
            << r.corruption << '\n';
  Table t({"part", "work", "start", "after warm-up", "peak", "end", "growth"});
  const auto row = [&](const char* part, const std::string& work, const MemoryTrace& m) {
    t.add({part, work, fmt("%.1f MiB", m.start / kMiB), fmt("%.1f MiB", m.warm / kMiB),
           fmt("%.1f MiB", m.peak / kMiB), fmt("%.1f MiB", m.end / kMiB),
           fmt("%+.2f MiB", m.growth() / kMiB)});
  };
  row("simulator", fmt("%ld steps, %ld episodes, %.0f s", r.steps, r.sim.episodes, r.sim.seconds),
      r.sim.memory);
  row("navigation", fmt("%ld legs (%ld reached), %.0f s", r.legs, r.nav.reached, r.nav.seconds),
      r.nav.memory);
  t.print();
  std::cout << fmt("resident memory: start %.1f MiB, peak %.1f MiB; bound on growth %.0f MiB: ",
                   r.rss_start / kMiB, r.peak / kMiB, r.bound_mib)
            << (r.within ? "held" : "EXCEEDED") << '\n';
}

}  // namespace

int runSoak(int argc, char** argv) {
  Args args;
  args.option("scene", "scene YAML with moving agents", "data/scenes/crowd_01.yaml")
      .option("sim-steps", "simulator steps", "1000000")
      .option("legs", "navigation legs (goal after goal, 25 per episode)", "10000")
      .option("corruption", "sensor corruption in both parts",
              "sectors:fraction=25%,k=2+dropout:p=0.05+noise:sigma=0.02")
      .option("controller", "local controller of the legs: " + joinedControllerNames(),
              "pure-pursuit")
      .option("policy", "policy file for the learned controllers",
              std::string(compose::kShippedPolicy))
      .option("planner", "global planner of the legs", compose::MethodSpec{}.planner)
      .option("bound-mib", "allowed growth of resident memory after the warm-up (MiB)", "16")
      .option("seed", "seed of commands, goals and episodes", "1")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav soak [--scene FILE] [--sim-steps N] [--legs N] [--json]\n\n"
                 "Runs the simulator (moving agents, corrupted LiDAR, a random wander) for N "
                 "steps, then\nnavigation legs to random free goals, sampling the resident "
                 "memory (/proc/self/statm).\nGrowth = the last sample minus the last one of "
                 "the first tenth of each part (warm-up);\nexit code 1 when a part grew by "
                 "more than --bound-mib.\n\n"
              << args.help();
    return 0;
  }
  const long steps = args.getInt("sim-steps", 0, 100'000'000);
  const long legs = args.getInt("legs", 0, 10'000'000);
  const double bound = args.getPositive("bound-mib", 1e6);
  const std::uint64_t seed = args.getSeed("seed");
  const std::string corruption = args.get("corruption");
  auto loaded = world::loadSceneOrMap(args.get("scene"));
  auto* scene = std::get_if<world::Scene>(&loaded);
  if (!scene) throw UsageError("--scene must be a scene YAML (got a bare map)");
  compose::MethodSpec method;
  method.controller = args.get("controller");
  method.policy = args.get("policy");
  method.planner = args.get("planner");
  method.corruption = corruption;
  method.validate();

  const double rss_start = residentBytes();
  SimSoak sim;
  if (steps > 0) sim = soakSimulator(*scene, corruption, steps, seed);
  LegSoak nav;
  if (legs > 0) nav = soakLegs(*scene, corruption, legs, method, seed);
  SoakReport report;
  report.scene = scene->name;
  report.agents = static_cast<long>(scene->agents.size());
  report.corruption = corruption;
  report.steps = steps;
  report.legs = legs;
  report.rss_start = rss_start;
  report.peak = std::max({rss_start, sim.memory.peak, nav.memory.peak});
  report.bound_mib = bound;
  report.within = sim.memory.growth() <= bound * kMiB && nav.memory.growth() <= bound * kMiB;
  report.sim = sim;
  report.nav = nav;
  if (args.has("json"))
    printJson(report);
  else
    printTable(report);
  if (!report.within) {
    std::cerr << "hybridnav soak: resident memory grew by more than " << bound
              << " MiB after the warm-up\n";
    return 1;
  }
  return 0;
}

}  // namespace hybridnav::cli
