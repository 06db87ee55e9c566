// hybridnav: the command line. One subcommand per job; bad input is one line on stderr and
// exit code 2. Whatever a message holds, it is printed with its control characters escaped,
// so it stays one line.
#include "hybridnav/cli/run_cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "commands.hpp"
#include "hybridnav/cli/version.hpp"
#include "hybridnav/core/error.hpp"

namespace {

using hybridnav::core::escaped;

void printUsage(const std::vector<hybridnav::cli::Command>& commands) {
  std::cout << "usage: hybridnav <command> [options]   (hybridnav <command> --help for options)\n"
               "       hybridnav --version\n"
               "\nHeadless planning-plus-learning robot navigation.\n\ncommands:\n";
  for (const auto& c : commands) {
    std::string name = "  " + c.name;
    if (name.size() < 14) name.resize(14, ' ');
    std::cout << name << ' ' << c.summary << '\n';
  }
}

/// Runs one command: bad input is one line on stderr and exit code 2, an internal error exit
/// code 1.
int runCommand(const hybridnav::cli::Command& c, int argc, char** argv) {
  const std::string& name = c.name;
  try {
    return c.run(argc, argv);
  } catch (const hybridnav::cli::UsageError& e) {
    std::cerr << "hybridnav " << name << ": " << escaped(e.what()) << " (see hybridnav " << name
              << " --help)\n";
    return 2;
  } catch (const hybridnav::core::InputError& e) {
    std::cerr << "hybridnav " << name << ": " << escaped(e.what()) << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "hybridnav " << name << ": out of memory (an input larger than this machine "
              << "holds; see the bounds in docs/reliability.md)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hybridnav " << name << ": internal error: " << escaped(e.what()) << '\n';
    return 1;
  }
}

}  // namespace

namespace hybridnav::cli {

int runCli(int argc, char** argv) {
  const auto commands = hybridnav::cli::allCommands();
  if (argc < 2 || !std::strcmp(argv[1], "help")) {
    printUsage(commands);
    return argc < 2 ? 2 : 0;
  }
  // CLI11 picks the subcommand (each hands everything after its name to its own parser) and
  // reads the global flags; an unknown first word is one line and exit code 2.
  CLI::App app("Headless planning-plus-learning robot navigation.", "hybridnav");
  app.set_help_flag();
  bool help = false, version = false;
  app.add_flag("-h,--help", help);
  app.add_flag("--version", version);
  app.require_subcommand(0, 1);
  for (const auto& c : commands) app.add_subcommand(c.name, c.summary)->prefix_command();
  std::vector<std::string> args(argv + 1, argv + argc);
  std::reverse(args.begin(), args.end());  // CLI11 consumes a reversed vector
  try {
    app.parse(args);
  } catch (const CLI::ParseError&) {
    std::cerr << "hybridnav: unknown command " << hybridnav::core::quote(argv[1])
              << " (hybridnav --help lists them)\n";
    return 2;
  }
  const std::vector<CLI::App*> chosen = app.get_subcommands();
  if (chosen.empty()) {
    if (version) {
      std::cout << versionLine() << '\n';
      return 0;
    }
    printUsage(commands);
    return help ? 0 : 2;
  }
  const std::string name = chosen.front()->get_name();
  if (name != argv[1]) {
    std::cerr << "hybridnav: give the command first, then its options (hybridnav " << name
              << " --help)\n";
    return 2;
  }
  const auto command = std::find_if(commands.begin(), commands.end(),
                                    [&](const Command& c) { return c.name == name; });
  return runCommand(*command, argc - 1, argv + 1);
}

}  // namespace hybridnav::cli
