// The hybridnav executable: the command set of hybridnav::cli::runCli.
#include "hybridnav/cli/run_cli.hpp"

int main(int argc, char** argv) {
  return hybridnav::cli::runCli(argc, argv);
}
