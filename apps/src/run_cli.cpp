// hybridnav: the command line. One subcommand per job; bad input is one line on stderr and
// exit code 2. Whatever a message holds, it is printed with its control characters escaped,
// so it stays one line.
#include "hybridnav/cli/run_cli.hpp"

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

}  // namespace

namespace hybridnav::cli {

int runCli(int argc, char** argv) {
  const auto commands = hybridnav::cli::allCommands();
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    printUsage(commands);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::cout << versionLine() << '\n';
    return 0;
  }
  const std::string name = argv[1];
  for (const auto& c : commands) {
    if (c.name != name) continue;
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const hybridnav::cli::UsageError& e) {
      std::cerr << "hybridnav " << name << ": " << escaped(e.what()) << " (see hybridnav " << name
                << " --help)\n";
      return 2;
    } catch (const hybridnav::core::InputError& e) {
      std::cerr << "hybridnav " << name << ": " << escaped(e.what()) << '\n';
      return 2;
    } catch (const std::bad_alloc&) {
      std::cerr << "hybridnav " << name << ": out of memory (an input larger than this machine "
                << "holds; see the bounds in README.md)\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "hybridnav " << name << ": internal error: " << escaped(e.what()) << '\n';
      return 1;
    }
  }
  std::cerr << "hybridnav: unknown command " << hybridnav::core::quote(name)
            << " (hybridnav --help lists them)\n";
  return 2;
}

}  // namespace hybridnav::cli
