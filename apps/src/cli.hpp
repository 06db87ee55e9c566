#pragma once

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
  /// \brief Parses argv[first..argc); throws UsageError on anything undeclared.
  void parse(int argc, char** argv, int first);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;
  /// \brief Value of a flag that must be given; UsageError naming it otherwise.
  std::string require(const std::string& name) const;
  double getDouble(const std::string& name) const;
  long getInt(const std::string& name) const;
  bool isSet(const std::string& name) const { return has(name); }
  /// \brief For each of these options that was given, the folder it names a file in must
  /// exist; UsageError naming the option otherwise (checked before any long run).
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
};

/// \brief Removes what killed earlier runs left next to the files these options name
/// (world::removeStaleTemporaries), before a command starts its work.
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
  Progress(std::string what, long total, std::string unit);
  void update(long done);
  void finish();

 private:
  std::string what_, unit_;
  long total_ = 0;
  long last_decile_ = -1;
  bool tty_ = false;
  double start_ = 0.0;
};

}  // namespace hybridnav::cli
