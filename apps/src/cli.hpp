#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::cli {

/// \brief Bad usage of the command line: unknown flag, missing value. Exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// \brief Parsed `--flag value` / `--switch` arguments of one subcommand.
///
/// Every flag a subcommand accepts is declared up front; anything else is a UsageError that
/// names it, so a typo never silently falls back to a default.
class Args {
 public:
  /// \brief Declares a flag that takes a value.
  Args& option(const std::string& name, const std::string& help, std::string fallback = "");
  /// \brief Declares a boolean switch.
  Args& flag(const std::string& name, const std::string& help);
  /// \brief Declares that options `a` and `b` (declared before) cannot be given together.
  Args& exclusive(const std::string& a, const std::string& b);
  /// \brief Parses argv[first..argc) with CLI11 (`--name value` or `--name=value`; the last
  /// of a repeated option wins); throws UsageError on anything undeclared, a missing value, a
  /// value given to a switch, or two exclusive options together.
  void parse(int argc, char** argv, int first);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;
  /// \brief Value of a flag that must be given; UsageError naming it otherwise.
  std::string require(const std::string& name) const;
  /// \brief A finite number in [lo, hi]; UsageError naming the option and the range otherwise.
  double getDouble(const std::string& name, double lo, double hi) const;
  /// \brief A finite number in (0, hi].
  double getPositive(const std::string& name, double hi) const;
  /// \brief An integer in [lo, hi], checked before any narrowing: every integer option goes
  /// through this, so a value beyond the range is a UsageError, never a wrapped int.
  long getInt(const std::string& name, long lo, long hi) const;
  /// \brief A seed: an integer in [0, kMaxSeed] (limits.hpp), the one rule of every command.
  std::uint64_t getSeed(const std::string& name) const;
  bool isSet(const std::string& name) const { return has(name); }
  /// \brief For each of these options that was given, the folder it names a file in must
  /// exist and the file itself must not be a directory; UsageError naming the option
  /// otherwise (checked before any long run, so no work is lost at the end).
  void requireOutputFolders(std::initializer_list<const char*> names) const;
  /// \brief Option help lines for --help.
  std::string help() const;

 private:
  struct Spec {
    std::string help;
    std::string fallback;
    bool takes_value = true;
  };
  std::map<std::string, Spec> specs_;
  std::vector<std::string> order_;
  std::map<std::string, std::string> values_;
  std::vector<std::pair<std::string, std::string>> exclusive_;
};

/// \brief Why `file` cannot be written as a file (its folder is missing, or it is a folder
/// itself), or nullopt when it can.
std::optional<std::string> outputFileProblem(const std::filesystem::path& file);
/// \brief Removes what killed earlier runs left next to the files these options name
/// (core::removeStaleTemporaries), before a command starts its work.
void removeStaleTemporaries(const Args& args, std::initializer_list<const char*> names);

/// \brief One subcommand: its name, a one-line summary and its entry point.
struct Command {
  std::string name;
  std::string summary;
  std::function<int(int argc, char** argv)> run;  ///< argv[0] is the subcommand name
};

}  // namespace hybridnav::cli

namespace hybridnav::cli {

/// \brief A progress line on stderr for long work: done/total, rate and ETA. Rewrites one
/// line on a terminal; elsewhere prints a line at every tenth of the work.
class Progress {
 public:
  /// \brief Reports `what: done/total unit, rate, ETA` on stderr: rewritten in place at most
  /// twice a second on a terminal; silent when stderr is not a terminal, unless
  /// HYBRIDNAV_PROGRESS=1 asks for it (then one line per tenth of the work).
  Progress(std::string what, long total, std::string unit);
  /// \brief `done` units of `total` are done; `detail` is appended to the line.
  void update(long done, const std::string& detail = {});
  /// \brief The same when the total is known only once the work has started.
  void update(long done, long total) {
    total_ = total;
    update(done);
  }
  /// \brief The first `units` run at another pace (TD3's warm-up steps, no updates): until
  /// they are done the line says so instead of an ETA, afterwards the ETA counts only the
  /// pace since.
  void setWarmup(long units) { warmup_ = units; }
  /// \brief Ends the line on a terminal.
  void finish();
  /// \brief Whether anything is printed: stderr is a terminal or HYBRIDNAV_PROGRESS=1.
  static bool enabled();

 private:
  std::string what_, unit_;
  long total_ = 0;
  long warmup_ = 0;
  long last_decile_ = -1;
  bool tty_ = false;
  bool on_ = false;
  bool started_ = false;
  bool warm_done_ = false;
  long base_done_ = 0;  // where the pace is measured from (first report, or warm-up end)
  double base_time_ = 0.0;
  double last_print_ = -1.0;
};

}  // namespace hybridnav::cli
