#pragma once

namespace hybridnav::cli {

/// \brief The `hybridnav` command line as a library call: argv[1] names the subcommand (scene,
/// plan, plan-bench, navigate, train, ...), the rest are its options, exactly as for the
/// installed `hybridnav` executable, whose main() is this one call. Returns the exit code (0,
/// 2 on bad input with one line on stderr, 1 on an internal error).
///
/// An outside project gets its own planners and controllers into every subcommand by
/// registering them first (planning::registerPlanner, compose::registerController) in its own
/// main() and then calling runCli(argc, argv): they are listed and run like the built-in
/// ones. Link hybridnav::cli (find_package(hybridnav)).
int runCli(int argc, char** argv);

}  // namespace hybridnav::cli
