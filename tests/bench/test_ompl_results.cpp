#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hybridnav/bench/ompl_results.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "world/loader_fixtures.hpp"

using namespace hybridnav;
using bench::PlanRun;
using planning::PlanStatus;

namespace {

PlanRun makeRun(std::size_t planner, std::size_t scenario, PlanStatus status, bool valid,
                double time, std::optional<double> length, double reference,
                std::size_t waypoints) {
  PlanRun r;
  r.planner = planner;
  r.scenario = scenario;
  r.status = status;
  r.valid = valid;
  r.success = valid && (status == PlanStatus::Exact || status == PlanStatus::Approximate);
  r.time_s = time;
  r.length = length;
  if (r.success) r.ratio = *length / reference;
  r.waypoints = waypoints;
  return r;
}

/// Two planners on three scenarios, with every kind of missing value.
bench::PlanBenchResult sampleResult() {
  bench::PlanBenchResult r;
  r.experiment = "unit test";
  r.setup = "two planners\non three scenarios";
  r.config.planners = {"astar", "thetastar"};
  r.config.time_limit = 0.5;
  r.config.seed = 7;
  r.config.clearance_margin = 0.1;
  r.robot_radius = 0.25;
  r.scenarios = {{0, 10, 3, {}, {}, 5.0}, {0, 11, -1, {}, {}, 2.0}, {0, 12, 4, {}, {}, 4.0}};
  r.runs = {
      makeRun(0, 0, PlanStatus::Exact, true, 0.001, 5.0, 5.0, 4),
      makeRun(0, 1, PlanStatus::NoPath, false, 0.002, std::nullopt, 2.0, 0),
      makeRun(0, 2, PlanStatus::Approximate, false, 0.003, 3.0, 4.0, 2),  // a path, invalid
      makeRun(1, 0, PlanStatus::Exact, true, 0.125, 4.5, 5.0, 3),
      makeRun(1, 1, PlanStatus::Timeout, false, 0.5, std::nullopt, 2.0, 0),
      makeRun(1, 2, PlanStatus::Exact, true, 1e-5, 4.0, 4.0, 2),
  };
  r.summaries = bench::summarizeRuns(r.config.planners, r.runs);
  r.total_time_s = 1.25;
  r.host = "test host";
  r.cpu = "Test CPU";
  r.date = "2024-01-02 03:04:05";
  return r;
}

/// An independent reader of OMPL's benchmark log, following the conventions of
/// ompl_benchmark_statistics.py: whitespace tokens, "<<<|" ... "|>>>" blocks, rows of values
/// each followed by "; ", a "." after each planner.
struct ParsedLog {
  struct Planner {
    std::string name;
    std::vector<std::string> common;
    std::vector<std::string> properties;         // "name TYPE"
    std::vector<std::vector<std::string>> rows;  // one value per property
    std::string value(std::size_t row, const std::string& property) const {
      const auto it = std::find(properties.begin(), properties.end(), property);
      EXPECT_NE(it, properties.end()) << property;
      return it == properties.end() ? "?" : rows.at(row).at(it - properties.begin());
    }
  };
  std::string library, experiment, host, date, setup, cpu, seed;
  std::vector<std::string> experiment_properties;
  double time_limit = 0.0, memory = -1.0, total_time = 0.0;
  long runs_per_planner = 0;
  std::vector<std::string> status_names;
  std::vector<Planner> planners;
};

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

ParsedLog parseLog(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  auto next = [&]() {
    if (!std::getline(in, line)) throw std::runtime_error("log ends early");
    return line;
  };
  auto count = [&](const std::string& suffix) {
    const std::string l = next();
    if (l.size() < suffix.size() || l.compare(l.size() - suffix.size(), suffix.size(), suffix))
      throw std::runtime_error("expected '... " + suffix + "', got '" + l + "'");
    return std::stol(l);
  };
  auto block = [&]() {
    if (next() != "<<<|") throw std::runtime_error("expected <<<|");
    std::string value;
    while (next().rfind("|>>>", 0) != 0) value += line + "\n";
    return value;
  };
  ParsedLog log;
  auto t = tokens(next());
  if (t.size() != 3 || t[1] != "version") throw std::runtime_error("version line");
  log.library = t[0];
  t = tokens(next());
  if (t.at(0) != "Experiment") throw std::runtime_error("experiment line");
  log.experiment = t.back();
  for (long k = count("experiment properties"); k > 0; --k)
    log.experiment_properties.push_back(next());
  t = tokens(next());
  if (t.at(0) != "Running") throw std::runtime_error("host line");
  log.host = t.back();
  t = tokens(next());
  if (t.at(0) != "Starting") throw std::runtime_error("date line");
  for (std::size_t k = 2; k < t.size(); ++k) log.date += (k > 2 ? " " : "") + t[k];
  log.setup = block();
  log.cpu = block();
  t = tokens(next());
  if (t.size() != 5 || t[3] != "random") throw std::runtime_error("seed line");
  log.seed = t[0];
  log.time_limit = std::stod(next());
  if (tokens(line).back() != "run") throw std::runtime_error("time limit line");
  log.memory = std::stod(next());
  log.runs_per_planner = count("runs per planner");
  log.total_time = std::stod(next());
  if (count("enum type") != 1) throw std::runtime_error("one enum expected");
  std::istringstream enums(next());
  std::string item;
  std::getline(enums, item, '|');
  if (item != "status") throw std::runtime_error("status enum expected");
  while (std::getline(enums, item, '|')) log.status_names.push_back(item);
  for (long p = count("planners"); p > 0; --p) {
    ParsedLog::Planner planner;
    planner.name = next();
    for (long k = count("common properties"); k > 0; --k) planner.common.push_back(next());
    for (long k = count("properties for each run"); k > 0; --k)
      planner.properties.push_back(next());
    for (long k = count("runs"); k > 0; --k) {
      const std::string row = next();
      std::vector<std::string> values;
      std::size_t start = 0;
      for (std::size_t sep; (sep = row.find("; ", start)) != std::string::npos; start = sep + 2)
        values.push_back(row.substr(start, sep - start));
      if (start != row.size()) throw std::runtime_error("row does not end with '; '");
      planner.rows.push_back(values);
    }
    if (next() != ".") throw std::runtime_error("expected '.' after the runs");
    log.planners.push_back(planner);
  }
  if (std::getline(in, line)) throw std::runtime_error("text after the last planner");
  return log;
}

class Sqlite {
 public:
  explicit Sqlite(const std::filesystem::path& file) {
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      ADD_FAILURE() << "cannot open " << file;
  }
  ~Sqlite() { sqlite3_close(db_); }
  /// Every row of a query, NULL as "NULL", numbers as SQLite prints them.
  std::vector<std::vector<std::string>> query(const std::string& sql) const {
    sqlite3_stmt* st = nullptr;
    std::vector<std::vector<std::string>> rows;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
      return rows;
    }
    while (sqlite3_step(st) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        const auto* v = sqlite3_column_text(st, c);
        row.push_back(sqlite3_column_type(st, c) == SQLITE_NULL ? "NULL"
                                                                : reinterpret_cast<const char*>(v));
      }
      rows.push_back(row);
    }
    sqlite3_finalize(st);
    return rows;
  }
  std::vector<std::string> columns(const std::string& table) const {
    std::vector<std::string> out;
    for (const auto& r : query("PRAGMA table_info(" + table + ")"))
      out.push_back(r[1] + " " + r[2]);
    return out;
  }
  std::string scalar(const std::string& sql) const {
    const auto rows = query(sql);
    return rows.empty() || rows[0].empty() ? "?" : rows[0][0];
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace

TEST(OmplResults, RunPropertiesAreSortedAsOmplWritesThem) {
  const auto& props = bench::omplRunProperties();
  ASSERT_EQ(props.size(), 11u);
  for (std::size_t k = 1; k < props.size(); ++k)
    EXPECT_LT(props[k - 1].name + " " + props[k - 1].type, props[k].name + " " + props[k].type);
}

TEST(OmplResults, LogReadsBackWithCountsAndValues) {
  const auto result = sampleResult();
  const ParsedLog log = parseLog(bench::formatOmplLog(result));
  EXPECT_EQ(log.library, "hybridnav");
  EXPECT_EQ(log.experiment, "unit_test");
  EXPECT_EQ(log.host, "test_host");
  EXPECT_EQ(log.date, "2024-01-02 03:04:05");
  EXPECT_EQ(log.setup, "two planners\non three scenarios\n");
  EXPECT_EQ(log.cpu, "Test CPU\n");
  EXPECT_EQ(log.experiment_properties,
            (std::vector<std::string>{"clearance_margin REAL = 0.1", "robot_radius REAL = 0.25"}));
  EXPECT_EQ(log.seed, "7");
  EXPECT_DOUBLE_EQ(log.time_limit, 0.5);
  EXPECT_DOUBLE_EQ(log.memory, 0.0);
  EXPECT_EQ(log.runs_per_planner, 3);
  EXPECT_DOUBLE_EQ(log.total_time, 1.25);
  ASSERT_EQ(log.status_names.size(), 9u);
  EXPECT_EQ(log.status_names[static_cast<int>(PlanStatus::TimeCap)], "time_cap");
  EXPECT_EQ(log.status_names[static_cast<int>(PlanStatus::Timeout)], "timeout");
  EXPECT_EQ(log.status_names[static_cast<int>(PlanStatus::NoPath)], "no_path");

  ASSERT_EQ(log.planners.size(), 2u);
  EXPECT_EQ(log.planners[0].name, "astar");
  EXPECT_EQ(log.planners[1].name, "thetastar");
  for (std::size_t p = 0; p < 2; ++p) {
    const auto& pl = log.planners[p];
    EXPECT_EQ(pl.common, (std::vector<std::string>{"seed = 7"}));
    ASSERT_EQ(pl.properties.size(), 11u);
    ASSERT_EQ(pl.rows.size(), 3u);
    for (std::size_t s = 0; s < 3; ++s) {
      ASSERT_EQ(pl.rows[s].size(), 11u);
      const auto& run = result.runs[p * 3 + s];
      const auto& sc = result.scenarios[s];
      EXPECT_DOUBLE_EQ(std::stod(pl.value(s, "time REAL")), run.time_s);
      EXPECT_EQ(std::stoi(pl.value(s, "status ENUM")), static_cast<int>(run.status));
      EXPECT_EQ(pl.value(s, "solved BOOLEAN"), run.success ? "1" : "0");
      EXPECT_EQ(pl.value(s, "correct solution BOOLEAN"), run.valid ? "1" : "0");
      EXPECT_EQ(pl.value(s, "scenario INTEGER"), std::to_string(sc.id));
      EXPECT_EQ(pl.value(s, "bucket INTEGER"), sc.bucket < 0 ? "" : std::to_string(sc.bucket));
      EXPECT_DOUBLE_EQ(std::stod(pl.value(s, "reference length REAL")), sc.reference_length);
      if (run.length) {
        EXPECT_DOUBLE_EQ(std::stod(pl.value(s, "solution length REAL")), *run.length);
      } else {
        EXPECT_EQ(pl.value(s, "solution length REAL"), "");
      }
      if (run.ratio) {
        EXPECT_DOUBLE_EQ(std::stod(pl.value(s, "length ratio REAL")), *run.ratio);
      } else {
        EXPECT_EQ(pl.value(s, "length ratio REAL"), "");
      }
      EXPECT_EQ(pl.value(s, "solution segments INTEGER"),
                run.waypoints ? std::to_string(run.waypoints - 1) : "");
    }
  }
  EXPECT_EQ(log.planners[1].value(0, "length ratio REAL"), "0.9");
  EXPECT_EQ(log.planners[0].value(2, "approximate solution BOOLEAN"), "1");
}

TEST(OmplResults, DatabaseHasOmplSchemaRowsAndValues) {
  test::TempDir dir;
  const auto file = dir.path() / "results.db";
  const auto result = sampleResult();
  bench::writeOmplDatabase(result, file);
  const Sqlite db(file);

  EXPECT_EQ(db.columns("experiments"),
            (std::vector<std::string>{"id INTEGER", "name VARCHAR(512)", "totaltime REAL",
                                      "timelimit REAL", "memorylimit REAL", "runcount INTEGER",
                                      "version VARCHAR(128)", "hostname VARCHAR(1024)",
                                      "cpuinfo TEXT", "date DATETIME", "seed VARCHAR(24)",
                                      "setup TEXT", "clearance_margin REAL", "robot_radius REAL"}));
  EXPECT_EQ(db.columns("plannerConfigs"),
            (std::vector<std::string>{"id INTEGER", "name VARCHAR(512)", "settings TEXT"}));
  EXPECT_EQ(db.columns("enums"),
            (std::vector<std::string>{"name VARCHAR(512)", "value INTEGER", "description TEXT"}));
  EXPECT_EQ(db.columns("progress"), (std::vector<std::string>{"runid INTEGER", "time REAL"}));
  EXPECT_EQ(
      db.columns("runs"),
      (std::vector<std::string>{
          "id INTEGER", "experimentid INTEGER", "plannerid INTEGER", "approximate_solution BOOLEAN",
          "bucket INTEGER", "correct_solution BOOLEAN", "length_ratio REAL",
          "reference_length REAL", "scenario INTEGER", "solution_length REAL",
          "solution_segments INTEGER", "solved BOOLEAN", "status ENUM", "time REAL"}));
  const auto views = db.query("SELECT name FROM sqlite_master WHERE type = 'view' ORDER BY name");
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0][0], "bestPlannerConfigs");
  EXPECT_EQ(views[1][0], "bestPlannerConfigsPerExperiment");

  EXPECT_EQ(db.scalar("SELECT count(*) FROM experiments"), "1");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM plannerConfigs"), "2");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM runs"), "6");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM enums WHERE name = 'status'"), "9");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM progress"), "0");

  const auto exp = db.query(
      "SELECT name, runcount, timelimit, memorylimit, hostname, date, seed, setup, version, "
      "robot_radius, clearance_margin, totaltime FROM experiments");
  ASSERT_EQ(exp.size(), 1u);
  EXPECT_EQ(exp[0][0], "unit_test");
  EXPECT_EQ(exp[0][1], "3");
  EXPECT_DOUBLE_EQ(std::stod(exp[0][2]), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(exp[0][3]), 0.0);
  EXPECT_EQ(exp[0][4], "test_host");
  EXPECT_EQ(exp[0][5], "2024-01-02 03:04:05");
  EXPECT_EQ(exp[0][6], "7");
  EXPECT_EQ(exp[0][7], "two planners\non three scenarios\n");
  EXPECT_EQ(exp[0][8].rfind("hybridnav ", 0), 0u);
  EXPECT_DOUBLE_EQ(std::stod(exp[0][9]), 0.25);
  EXPECT_DOUBLE_EQ(std::stod(exp[0][10]), 0.1);
  EXPECT_DOUBLE_EQ(std::stod(exp[0][11]), 1.25);
  EXPECT_EQ(db.query("SELECT name, settings FROM plannerConfigs ORDER BY id"),
            (std::vector<std::vector<std::string>>{{"astar", "seed = 7\n;"},
                                                   {"thetastar", "seed = 7\n;"}}));
  EXPECT_EQ(db.scalar("SELECT description FROM enums WHERE name = 'status' AND value = " +
                      std::to_string(static_cast<int>(PlanStatus::Timeout))),
            "timeout");

  const auto rows = db.query(
      "SELECT runs.experimentid, plannerConfigs.name, scenario, bucket, status, solved, "
      "correct_solution, solution_length, length_ratio, solution_segments, time, "
      "typeof(solved), typeof(time) FROM runs JOIN plannerConfigs ON runs.plannerid = "
      "plannerConfigs.id ORDER BY runs.id");
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& run = result.runs[k];
    const auto& sc = result.scenarios[run.scenario];
    const auto& row = rows[k];
    EXPECT_EQ(row[0], "1");
    EXPECT_EQ(row[1], result.config.planners[run.planner]);
    EXPECT_EQ(row[2], std::to_string(sc.id));
    EXPECT_EQ(row[3], sc.bucket < 0 ? "NULL" : std::to_string(sc.bucket));
    EXPECT_EQ(row[4], std::to_string(static_cast<int>(run.status)));
    EXPECT_EQ(row[5], run.success ? "1" : "0");
    EXPECT_EQ(row[6], run.valid ? "1" : "0");
    if (run.length) {
      EXPECT_DOUBLE_EQ(std::stod(row[7]), *run.length);
    } else {
      EXPECT_EQ(row[7], "NULL");
    }
    if (run.ratio) {
      EXPECT_DOUBLE_EQ(std::stod(row[8]), *run.ratio);
    } else {
      EXPECT_EQ(row[8], "NULL");
    }
    EXPECT_EQ(row[9], run.waypoints ? std::to_string(run.waypoints - 1) : "NULL");
    EXPECT_DOUBLE_EQ(std::stod(row[10]), run.time_s);
    EXPECT_EQ(row[11], "integer");
    EXPECT_EQ(row[12], "real");
  }
  // The views rank planners by mean success, as Planner Arena reads them.
  const auto best = db.query("SELECT plannerid, avg_solved FROM bestPlannerConfigs");
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(best[0][0], "2");
  EXPECT_NEAR(std::stod(best[0][1]), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(std::stod(best[1][1]), 1.0 / 3.0, 1e-12);
}

TEST(OmplResults, FilesAreReplacedAtomicallyAndBadFoldersAreErrors) {
  test::TempDir dir;
  const auto db_file = dir.write("r.db", "not a database");
  const auto log_file = dir.write("r.log", "old");
  const auto result = sampleResult();
  bench::writeOmplDatabase(result, db_file);
  bench::writeOmplLog(result, log_file);
  EXPECT_EQ(Sqlite(db_file).scalar("SELECT count(*) FROM runs"), "6");
  EXPECT_EQ(core::readFile(log_file), bench::formatOmplLog(result));
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"r.db", "r.log"}));  // no temporary files left

  const auto missing = dir.path() / "no" / "such" / "r.db";
  test::expectInputError([&] { bench::writeOmplDatabase(result, missing); }, {missing.string()});
  test::expectInputError([&] { bench::writeOmplLog(result, dir.path() / "no" / "r.log"); },
                         {"r.log"});
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "no"));
}
