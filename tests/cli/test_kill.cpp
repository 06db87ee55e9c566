// kill -9 at any moment: `hybridnav train` resumed after every kill ends with the same policy,
// checkpoint and log as an uninterrupted run; `plan-bench --db` and `explore --out` leave
// their target old, absent or complete, never partial; what a kill leaves next to a target is
// removed at the next start.
//
// Kill moments are drawn from a seeded generator as fractions of an uninterrupted run's wall
// time, and some kills wait for the moment a temporary file of the target appears (a kill
// during the write itself).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/child_process.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "world/loader_fixtures.hpp"

using namespace hybridnav;
using test::ChildProcess;
using test::TempDir;
namespace fs = std::filesystem;

namespace {

const fs::path kBinary = HYBRIDNAV_CLI_BINARY;
const fs::path kSource = HYBRIDNAV_SOURCE_DIR;

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

/// A process id no process has: a child that has exited and been reaped.
long deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

/// Temporaries a killed writer of `target` left: `.<name>.tmp<pid>` of the dead process.
void plantStaleTemporary(const fs::path& target) {
  std::ofstream(target.parent_path() /
                ("." + target.filename().string() + ".tmp" + std::to_string(deadPid())))
      << "partial";
}

/// Runs to the end; the wall time in seconds.
double runToEnd(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& log) {
  ChildProcess p(kBinary, args, cwd, log);
  EXPECT_EQ(p.wait(), 0) << "see " << log;
  return p.elapsed();
}

/// The next kill: at a random moment within `fraction_max` of the reference time, or (every
/// third kill) the moment the target's temporary file appears. Returns whether the process
/// was killed (false: it finished first, with exit code 0).
bool killSomewhere(ChildProcess& p, std::mt19937_64& rng, int k, double reference_s,
                   const fs::path& target, double fraction_max = 0.9) {
  if (k % 3 == 2) {
    const fs::path tmp = target.parent_path() /
                         ("." + target.filename().string() + ".tmp" + std::to_string(p.pid()));
    while (!p.finished()) {
      std::error_code ec;
      if (fs::exists(tmp, ec)) return p.kill9();
      if (p.elapsed() > 10.0 * reference_s + 5.0) return p.kill9();
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  } else {
    const double at = std::uniform_real_distribution<double>(0.05, fraction_max)(rng) * reference_s;
    if (!p.waitUntil(at)) return p.kill9();
  }
  EXPECT_EQ(p.wait(), 0);
  return false;
}

std::vector<std::string> csvRows(const fs::path& p) {
  std::istringstream in(core::readFile(p));
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

/// The row without column `skip` (0-based).
std::string withoutColumn(const std::string& row, std::size_t skip) {
  std::stringstream s(row);
  std::string cell, out;
  for (std::size_t k = 0; std::getline(s, cell, ','); ++k)
    if (k != skip) out += cell + ",";
  return out;
}

}  // namespace

TEST(KillNine, TrainResumedAfterEveryKillEndsWithTheSameBytes) {
  const TempDir dir;
  const fs::path straight = dir.path() / "straight", killed = dir.path() / "killed";
  fs::create_directories(straight);
  fs::create_directories(killed);
  // The same relative paths in both folders: the policy's and checkpoint's metadata (which
  // record the config, with its checkpoint and log paths) are then the same too.
  const auto args = [&](bool resume) {
    std::vector<std::string> a = {"train",
                                  "--config",
                                  (kSource / "tests/data/kill_train.yaml").string(),
                                  "--out",
                                  "policy.safetensors",
                                  "--checkpoint",
                                  "ckpt.safetensors",
                                  "--checkpoint-every",
                                  "250",
                                  "--log",
                                  "log.csv",
                                  "--seed",
                                  "3"};
    if (resume) a.insert(a.end(), {"--resume", "ckpt.safetensors"});
    return a;
  };
  const fs::path log = dir.path() / "stderr.log";
  const double reference_s = runToEnd(args(false), straight, log);

  std::mt19937_64 rng(20240611);
  int kills = 0;
  for (int k = 0; k < 8; ++k) {
    ChildProcess p(kBinary, args(fs::exists(killed / "ckpt.safetensors")), killed, log);
    if (!killSomewhere(p, rng, k, reference_s, killed / "ckpt.safetensors", 0.6)) break;
    ++kills;
    // Whatever is there is whole: a checkpoint that loads, a policy that loads.
    if (fs::exists(killed / "ckpt.safetensors")) {
      const auto ckpt = nn::SafeTensors::load(killed / "ckpt.safetensors");
      EXPECT_EQ(ckpt.metadataValue("kind"), "checkpoint");
    }
    if (fs::exists(killed / "policy.safetensors")) {
      EXPECT_NO_THROW(learning::loadPolicy(killed / "policy.safetensors"));
    }
  }
  EXPECT_GE(kills, 2);
  for (const char* name : {"ckpt.safetensors", "log.csv", "policy.safetensors"})
    plantStaleTemporary(killed / name);
  runToEnd(args(fs::exists(killed / "ckpt.safetensors")), killed, log);

  for (const char* name : {"policy.safetensors", "ckpt.safetensors"})
    EXPECT_TRUE(core::readFile(straight / name) == core::readFile(killed / name)) << name;
  // Log rows equal but for steps_per_s (column 8), the one wall-clock column.
  const auto a = csvRows(straight / "log.csv"), b = csvRows(killed / "log.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 1u + 40u);  // header, a row every 100 steps up to 4000
  for (std::size_t r = 0; r < a.size(); ++r)
    EXPECT_EQ(withoutColumn(a[r], 8), withoutColumn(b[r], 8)) << "row " << r;
  EXPECT_EQ(filesIn(killed),
            (std::set<std::string>{"ckpt.safetensors", "log.csv", "policy.safetensors"}));
}

namespace {

/// A 200 x 200 MovingAI map with 6 % blocked cells and 300 scenarios between free cells.
void writeMovingAiTask(const fs::path& map) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 200;
  std::vector<std::string> rows(n, std::string(n, '.'));
  for (auto& row : rows)
    for (char& c : row)
      if (u(rng) < 0.06) c = '@';
  std::string text = "type octile\nheight 200\nwidth 200\nmap\n";
  for (const auto& row : rows) text += row + "\n";
  core::writeFileAtomic(map, text);
  std::string scen = "version 1\n";
  std::uniform_int_distribution<int> cell(0, n - 1);
  for (int k = 0; k < 300;) {
    const int sx = cell(rng), sy = cell(rng), gx = cell(rng), gy = cell(rng);
    if (rows[sy][sx] == '@' || rows[gy][gx] == '@') continue;
    scen += std::to_string(k / 10) + "\tm.map\t200\t200\t" + std::to_string(sx) + "\t" +
            std::to_string(sy) + "\t" + std::to_string(gx) + "\t" + std::to_string(gy) + "\t1.0\n";
    ++k;
  }
  core::writeFileAtomic(map.string() + ".scen", scen);
}

/// A benchmark database is complete when SQLite finds it intact and it holds every run.
bool completeDatabase(const fs::path& file) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return false;
  }
  const auto scalar = [&](const char* sql) {
    sqlite3_stmt* st = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
    return out;
  };
  const bool ok = scalar("PRAGMA integrity_check") == "ok" &&
                  scalar("SELECT count(*) FROM runs") == "600" &&
                  scalar("SELECT count(*) FROM experiments") == "1";
  sqlite3_close(db);
  return ok;
}

}  // namespace

TEST(KillNine, PlanBenchDatabaseIsOldAbsentOrComplete) {
  const TempDir dir;
  writeMovingAiTask(dir.path() / "m.map");
  const fs::path db = dir.path() / "runs.db", log = dir.path() / "stderr.log";
  const std::vector<std::string> args = {"plan-bench",      "--movingai", "m.map",   "--planners",
                                         "astar,thetastar", "--db",       "runs.db", "--quiet"};
  std::mt19937_64 rng(99);
  // No database yet: after a kill there is none, or a complete one.
  const double reference_s = runToEnd(args, dir.path(), log);
  ASSERT_TRUE(completeDatabase(db));
  fs::remove(db);
  int kills = 0;
  for (int k = 0; k < 3; ++k) {
    ChildProcess p(kBinary, args, dir.path(), log);
    kills += killSomewhere(p, rng, k, reference_s, db);
    EXPECT_TRUE(!fs::exists(db) || completeDatabase(db)) << "kill " << k;
    fs::remove(db);
  }
  // An old database: after a kill it is the old one, byte for byte, or a complete new one.
  runToEnd(args, dir.path(), log);
  const std::string old = core::readFile(db);
  for (int k = 0; k < 6; ++k) {
    ChildProcess p(kBinary, args, dir.path(), log);
    kills += killSomewhere(p, rng, k, reference_s, db);
    ASSERT_TRUE(fs::exists(db)) << "kill " << k;
    const std::string now = core::readFile(db);
    EXPECT_TRUE(now == old || completeDatabase(db)) << "kill " << k;
    if (now != old) core::writeFileAtomic(db, old);
  }
  EXPECT_GE(kills, 3);
  plantStaleTemporary(db);
  std::ofstream(dir.path() / (".runs.db.tmp" + std::to_string(deadPid()) + "-journal")) << "j";
  runToEnd(args, dir.path(), log);
  EXPECT_TRUE(completeDatabase(db));
  EXPECT_EQ(filesIn(dir.path()),
            (std::set<std::string>{"m.map", "m.map.scen", "runs.db", "stderr.log"}));
}

TEST(KillNine, ExploreMapIsOldAbsentOrComplete) {
  const TempDir dir;
  const std::string scene = (kSource / "data/scenes/explore_01.yaml").string();
  const auto args = [&](const char* seconds, const char* out) {
    return std::vector<std::string>{"explore",      "--scene",      scene,
                                    "--controller", "pure-pursuit", "--time-limit",
                                    seconds,        "--out",        out};
  };
  const fs::path log = dir.path() / "stderr.log", map = dir.path() / "map.bt";
  // The complete result (explore is deterministic) and an older, smaller map.
  const double reference_s = runToEnd(args("40", "complete.bt"), dir.path(), log);
  runToEnd(args("5", "old.bt"), dir.path(), log);
  const std::string complete = core::readFile(dir.path() / "complete.bt");
  const std::string old = core::readFile(dir.path() / "old.bt");
  ASSERT_NE(complete, old);
  std::mt19937_64 rng(5);
  int kills = 0;
  for (int k = 0; k < 6; ++k) {
    const bool absent = k < 3;  // first without a previous map, then over the old one
    if (absent)
      fs::remove(map);
    else
      core::writeFileAtomic(map, old);
    ChildProcess p(kBinary, args("40", "map.bt"), dir.path(), log);
    kills += killSomewhere(p, rng, k, reference_s, map);
    if (!fs::exists(map)) {
      EXPECT_TRUE(absent) << "kill " << k << " removed the old map";
      continue;
    }
    const std::string now = core::readFile(map);
    EXPECT_TRUE(now == complete || (!absent && now == old)) << "kill " << k << ": partial map";
    EXPECT_NO_THROW(mapping::OccupancyMap::load(map));
  }
  EXPECT_GE(kills, 2);
  plantStaleTemporary(map);
  runToEnd(args("40", "map.bt"), dir.path(), log);
  EXPECT_EQ(core::readFile(map), complete);
  EXPECT_EQ(filesIn(dir.path()),
            (std::set<std::string>{"complete.bt", "map.bt", "old.bt", "stderr.log"}));
}
