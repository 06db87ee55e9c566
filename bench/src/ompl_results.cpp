#include "hybridnav/bench/ompl_results.hpp"

#include <sqlite3.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <system_error>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

#ifndef HYBRIDNAV_VERSION
#define HYBRIDNAV_VERSION "0.0.0"
#endif

namespace hybridnav::bench {
namespace {

using core::InputError;

constexpr const char* kLibrary = "hybridnav";
constexpr const char* kVersion = HYBRIDNAV_VERSION;

/// One cell of a run row: a number or NULL.
using Value = std::optional<double>;

/// The experiment properties, "<name> <TYPE>" and value, sorted by name.
std::vector<std::pair<std::string, double>> experimentProperties(const PlanBenchResult& r) {
  return {{"clearance_margin", r.config.clearance_margin}, {"robot_radius", r.robot_radius}};
}

/// The planner's common properties ("name = value" lines), sorted.
std::vector<std::string> commonProperties(const PlanBenchResult& r) {
  return {"seed = " + std::to_string(r.config.seed)};
}

/// Values of one run in omplRunProperties() order.
std::vector<Value> runValues(const PlanBenchResult& result, const PlanRun& run) {
  const PlanScenario& sc = result.scenarios.at(run.scenario);
  const auto b = [](bool v) -> Value { return v ? 1.0 : 0.0; };
  const auto finite = [](std::optional<double> v) -> Value {
    return v && std::isfinite(*v) ? v : std::nullopt;
  };
  return {
      b(run.status == planning::PlanStatus::Approximate),
      sc.bucket >= 0 ? Value(sc.bucket) : std::nullopt,
      b(run.valid),
      finite(run.ratio),
      sc.reference_length,
      static_cast<double>(sc.id),
      finite(run.length),
      run.waypoints > 0 ? Value(static_cast<double>(run.waypoints - 1)) : std::nullopt,
      b(run.success),
      static_cast<double>(static_cast<int>(run.status)),
      run.time_s,
  };
}

/// Shortest text that reads back as the same double.
std::string number(double v) {
  char buf[40];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : "nan";
}

std::string formatValue(const Value& v, const std::string& type) {
  if (!v) return "";
  if (type == "REAL") return number(*v);
  return std::to_string(static_cast<long long>(std::llround(*v)));
}

/// Log fields that the reader splits on whitespace must be one token.
std::string oneToken(std::string s) {
  for (char& c : s)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return s.empty() ? "NO_NAME" : s;
}

std::string withNewline(std::string s) {
  if (s.empty() || s.back() != '\n') s += '\n';
  return s;
}

std::string columnName(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == ' ') c = '_';
  return out;
}

/// A SQLite connection that closes itself, and statements that finalise themselves.
class Db {
 public:
  Db(const std::filesystem::path& file, std::string label) : label_(std::move(label)) {
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw InputError(label_ + ": cannot create the database: " + msg);
    }
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw InputError(label_ + ": " + msg);
    }
  }

  class Statement {
   public:
    Statement(Db& db, const std::string& sql) : db_(db) {
      if (sqlite3_prepare_v2(db.db_, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
        db.fail("cannot prepare '" + sql + "'");
    }
    ~Statement() { sqlite3_finalize(stmt_); }
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    void bindNull(int k) { sqlite3_bind_null(stmt_, k); }
    void bind(int k, double v) { sqlite3_bind_double(stmt_, k, v); }
    void bind(int k, long long v) { sqlite3_bind_int64(stmt_, k, v); }
    void bind(int k, const std::string& v) {
      sqlite3_bind_text(stmt_, k, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    }
    void run() {
      if (sqlite3_step(stmt_) != SQLITE_DONE) db_.fail("insert failed");
      sqlite3_reset(stmt_);
      sqlite3_clear_bindings(stmt_);
    }

   private:
    Db& db_;
    sqlite3_stmt* stmt_ = nullptr;
  };

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw InputError(label_ + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "out of memory"));
  }
  std::string label_;
  sqlite3* db_ = nullptr;
};

/// The tables of ompl_benchmark_statistics.py's schema (OMPL 1.5).
void createTables(Db& db) {
  db.exec(
      "CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), "
      "totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), "
      "hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT)");
  db.exec(
      "CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, "
      "name VARCHAR(512) NOT NULL, settings TEXT)");
  db.exec(
      "CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, "
      "PRIMARY KEY (name, value))");
  db.exec(
      "CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, "
      "plannerid INTEGER, "
      "FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE, "
      "FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE)");
  db.exec(
      "CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time), "
      "FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE)");
}

/// The experiment's row, with the properties the log adds as columns.
void insertExperiment(Db& db, const PlanBenchResult& r,
                      const std::vector<std::pair<std::string, double>>& exp_props) {
  std::string sql =
      "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, "
      "hostname, cpuinfo, date, seed, setup";
  for (const auto& [name, value] : exp_props) sql += ", " + name;
  sql += ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?";
  for (std::size_t k = 0; k < exp_props.size(); ++k) sql += ", ?";
  Db::Statement st(db, sql + ")");
  st.bind(1, oneToken(r.experiment));
  st.bind(2, r.total_time_s);
  st.bind(3, r.config.time_limit);
  st.bind(4, 0.0);
  st.bind(5, static_cast<long long>(r.scenarios.size()));
  st.bind(6, std::string(kLibrary) + " " + kVersion);
  st.bind(7, oneToken(r.host));
  st.bind(8, withNewline(r.cpu));
  st.bind(9, r.date);
  st.bind(10, std::to_string(r.config.seed));
  st.bind(11, withNewline(r.setup));
  for (std::size_t k = 0; k < exp_props.size(); ++k)
    st.bind(static_cast<int>(12 + k), exp_props[k].second);
  st.run();
}

/// One row per query run.
void insertRuns(Db& db, const PlanBenchResult& r) {
  const auto& props = omplRunProperties();
  std::string sql = "INSERT INTO runs (experimentid, plannerid";
  for (const auto& p : props) sql += ", " + columnName(p.name);
  sql += ") VALUES (1, ?";
  for (std::size_t k = 0; k < props.size(); ++k) sql += ", ?";
  Db::Statement st(db, sql + ")");
  for (const PlanRun& run : r.runs) {
    st.bind(1, static_cast<long long>(run.planner + 1));
    const auto values = runValues(r, run);
    for (std::size_t k = 0; k < props.size(); ++k) {
      const int col = static_cast<int>(k + 2);
      if (!values[k])
        st.bindNull(col);
      else if (props[k].type == "REAL")
        st.bind(col, *values[k]);
      else
        st.bind(col, static_cast<long long>(std::llround(*values[k])));
    }
    st.run();
  }
}

/// The two views the script computes after reading logs (no simplification time here).
void createViews(Db& db) {
  const std::string per_run =
      "SELECT plannerid, plannerConfigs.name AS plannerName, experimentid, solved, "
      "time AS total_time FROM plannerConfigs INNER JOIN experiments INNER JOIN runs "
      "ON plannerConfigs.id = runs.plannerid AND experiments.id = runs.experimentid";
  db.exec(
      "CREATE VIEW bestPlannerConfigsPerExperiment AS SELECT plannerid, experimentid, "
      "MIN(avg_solved) AS avg_solved, avg_total_time FROM (SELECT plannerid, plannerName, "
      "experimentid, AVG(solved) AS avg_solved, AVG(total_time) AS avg_total_time FROM (" +
      per_run +
      ") GROUP BY plannerid, experimentid) GROUP BY plannerName, experimentid "
      "ORDER BY avg_solved DESC, avg_total_time ASC");
  db.exec(
      "CREATE VIEW bestPlannerConfigs AS SELECT plannerid, MIN(avg_solved) AS avg_solved, "
      "avg_total_time FROM (SELECT plannerid, plannerName, AVG(solved) AS avg_solved, "
      "AVG(total_time) AS avg_total_time FROM (" +
      per_run +
      ") GROUP BY plannerid) GROUP BY plannerName ORDER BY avg_solved DESC, avg_total_time ASC");
}

void fillDatabase(Db& db, const PlanBenchResult& r) {
  // The schema of ompl_benchmark_statistics.py (OMPL 1.5), then the columns it adds per log.
  db.exec("PRAGMA foreign_keys = ON");
  db.exec("BEGIN TRANSACTION");
  createTables(db);
  const auto exp_props = experimentProperties(r);
  for (const auto& [name, value] : exp_props)
    db.exec("ALTER TABLE experiments ADD " + name + " REAL");
  for (const auto& p : omplRunProperties())
    db.exec("ALTER TABLE runs ADD " + columnName(p.name) + " " + p.type);
  insertExperiment(db, r, exp_props);
  {
    Db::Statement st(db, "INSERT INTO enums (name, value, description) VALUES (?, ?, ?)");
    for (const auto s : allPlanStatuses()) {
      st.bind(1, std::string("status"));
      st.bind(2, static_cast<long long>(static_cast<int>(s)));
      st.bind(3, std::string(planning::toString(s)));
      st.run();
    }
  }
  std::string settings;
  for (const auto& line : commonProperties(r)) settings += line + "\n;";
  {
    Db::Statement st(db, "INSERT INTO plannerConfigs (id, name, settings) VALUES (?, ?, ?)");
    for (std::size_t p = 0; p < r.config.planners.size(); ++p) {
      st.bind(1, static_cast<long long>(p + 1));
      st.bind(2, r.config.planners[p]);
      st.bind(3, settings);
      st.run();
    }
  }
  insertRuns(db, r);
  createViews(db);
  db.exec("COMMIT");
}

}  // namespace

const std::vector<OmplRunProperty>& omplRunProperties() {
  static const std::vector<OmplRunProperty> kProps{
      {"approximate solution", "BOOLEAN"},
      {"bucket", "INTEGER"},
      {"correct solution", "BOOLEAN"},
      {"length ratio", "REAL"},
      {"reference length", "REAL"},
      {"scenario", "INTEGER"},
      {"solution length", "REAL"},
      {"solution segments", "INTEGER"},
      {"solved", "BOOLEAN"},
      {"status", "ENUM"},
      {"time", "REAL"},
  };
  return kProps;
}

std::string formatOmplLog(const PlanBenchResult& r) {
  std::string out;
  const auto line = [&](const std::string& s) { out += s + '\n'; };
  line(std::string(kLibrary) + " version " + kVersion);
  line("Experiment " + oneToken(r.experiment));
  const auto exp_props = experimentProperties(r);
  line(std::to_string(exp_props.size()) + " experiment properties");
  for (const auto& [name, value] : exp_props) line(name + " REAL = " + number(value));
  line("Running on " + oneToken(r.host));
  line("Starting at " + r.date);
  out += "<<<|\n" + withNewline(r.setup) + "|>>>\n";
  out += "<<<|\n" + withNewline(r.cpu) + "|>>>\n";
  line(std::to_string(r.config.seed) + " is the random seed");
  line(number(r.config.time_limit) + " seconds per run");
  line("0 MB per run");
  line(std::to_string(r.scenarios.size()) + " runs per planner");
  line(number(r.total_time_s) + " seconds spent to collect the data");
  line("1 enum type");
  std::string statuses = "status";
  for (const auto s : allPlanStatuses()) statuses.append("|").append(planning::toString(s));
  line(statuses);
  line(std::to_string(r.config.planners.size()) + " planners");
  const auto& props = omplRunProperties();
  const std::size_t n = r.scenarios.size();
  for (std::size_t p = 0; p < r.config.planners.size(); ++p) {
    line(r.config.planners[p]);
    const auto common = commonProperties(r);
    line(std::to_string(common.size()) + " common properties");
    for (const auto& c : common) line(c);
    line(std::to_string(props.size()) + " properties for each run");
    for (const auto& prop : props) line(prop.name + " " + prop.type);
    line(std::to_string(n) + " runs");
    for (std::size_t s = 0; s < n; ++s) {
      const auto values = runValues(r, r.runs.at(p * n + s));
      std::string row;
      for (std::size_t k = 0; k < props.size(); ++k)
        row += formatValue(values[k], props[k].type) + "; ";
      line(row);
    }
    line(".");
  }
  return out;
}

void writeOmplLog(const PlanBenchResult& result, const std::filesystem::path& file) {
  core::writeFileAtomic(file, formatOmplLog(result));
}

void writeOmplDatabase(const PlanBenchResult& result, const std::filesystem::path& file) {
  core::removeStaleTemporaries(file);
  const std::filesystem::path tmp = core::temporaryPath(file);
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  try {
    {
      Db db(tmp, file.string());
      fillDatabase(db, result);
    }
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw InputError(file.string() + ": cannot replace the database: " + ec.message());
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    std::filesystem::remove(tmp.string() + "-journal", ec);
    throw;
  }
}

}  // namespace hybridnav::bench
