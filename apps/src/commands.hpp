#pragma once

#include <string>
#include <vector>

#include "cli.hpp"

namespace hybridnav::cli {

/// \brief Every subcommand of `hybridnav`, in the order `--help` lists them.
std::vector<Command> allCommands();

/// \brief The registered local controllers, comma separated (for --help).
std::string joinedControllerNames();

int runScene(int argc, char** argv);
int runRender(int argc, char** argv);
int runSimBench(int argc, char** argv);
int runPlan(int argc, char** argv);
int runPlanBench(int argc, char** argv);
int runNavigate(int argc, char** argv);
int runScore(int argc, char** argv);
int runExplore(int argc, char** argv);
int runTrain(int argc, char** argv);
int runEval(int argc, char** argv);
int runTd3Bench(int argc, char** argv);
int runGemmBench(int argc, char** argv);
int runEnvBench(int argc, char** argv);
int runTrainPredictor(int argc, char** argv);
int runStudy(int argc, char** argv);
int runSoak(int argc, char** argv);
int runPlot(int argc, char** argv);

}  // namespace hybridnav::cli
