// `hybridnav plot`: a training curve from a training log, or navigation summaries as bars.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "hybridnav/bench/plot.hpp"
#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "json.hpp"

namespace hybridnav::cli {
namespace {

constexpr std::size_t kMaxSummaries = 16;

std::vector<std::string> splitList(const std::string& spec) {
  std::vector<std::string> out;
  std::stringstream s(spec);
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(item);
  return out;
}

double rate(const nlohmann::json& summary, const char* key, const std::string& file) {
  const auto it = summary.find(key);
  if (it == summary.end() || !it->is_number())
    throw core::InputError(file + ": field 'summary." + key + "' missing or not a number");
  const double v = it->get<double>();
  if (!(v >= 0.0 && v <= 1.0))
    throw core::InputError(file + ": field 'summary." + key + "' must be in [0, 1], got " +
                           std::to_string(v));
  return v;
}

/// One `navigate --json` output: its summary's rates, labelled by its method.
bench::MethodRates readSummary(const std::string& file, const std::string& label) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(core::readFile(file));
  } catch (const nlohmann::json::parse_error& e) {
    throw core::InputError(file + ": not JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("summary") || !doc["summary"].is_object())
    throw core::InputError(file + ": no 'summary' object (write it with navigate --json)");
  bench::MethodRates m;
  m.label = label;
  if (m.label.empty()) {
    m.label = doc.value("controller", std::string("?"));
    const std::string corruption = doc.value("corruption", std::string());
    if (!corruption.empty()) m.label += ", damaged";
  }
  const nlohmann::json& s = doc["summary"];
  m.success = rate(s, "success_rate", file);
  m.collision = rate(s, "collision_rate", file);
  m.timeout = rate(s, "timeout_rate", file);
  return m;
}

}  // namespace

int runPlot(int argc, char** argv) {
  Args args;
  args.option("log", "training log CSV (written beside a policy by hybridnav train)")
      .option("navigation", "navigate --json outputs, comma separated (one bar group each)")
      .option("labels", "labels of the --navigation files, comma separated (default: controller)")
      .option("title", "chart title (default: the file name)")
      .option("png", "output picture (.png, or .svg)")
      .flag("help", "show this help");
  args.exclusive("log", "navigation");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav plot (--log FILE.csv | --navigation A.json[,B.json...]) "
                 "--png OUT\n\n"
                 "--log: the training curve against environment steps (episode and held-out "
                 "return,\nsuccess, collision and timeout rates, every loss column).\n"
                 "--navigation: success, collision and timeout rates per method as bars.\n\n"
              << args.help();
    return 0;
  }
  if (!args.has("log") && !args.has("navigation"))
    throw UsageError("give one of --log and --navigation");
  const std::string out = args.require("png");
  args.requireOutputFolders({"png"});
  if (args.has("log")) {
    const std::string log = args.get("log");
    const std::string title =
        args.has("title") ? args.get("title") : std::filesystem::path(log).stem().string();
    const std::vector<bench::Panel> panels =
        bench::trainingCurvePanels(bench::readNumericCsv(log), title);
    bench::writeChart(out, panels);
    std::cout << "training curve: " << panels.size() << " panels -> " << out << '\n';
    return 0;
  }
  const std::vector<std::string> files = splitList(args.get("navigation"));
  const std::vector<std::string> labels =
      args.has("labels") ? splitList(args.get("labels")) : std::vector<std::string>{};
  if (files.empty() || files.size() > kMaxSummaries)
    throw UsageError("--navigation: give 1 to " + std::to_string(kMaxSummaries) + " files");
  if (!labels.empty() && labels.size() != files.size())
    throw UsageError("--labels: " + std::to_string(labels.size()) + " labels for " +
                     std::to_string(files.size()) + " files");
  std::vector<bench::MethodRates> methods;
  for (std::size_t k = 0; k < files.size(); ++k)
    methods.push_back(readSummary(files[k], labels.empty() ? "" : labels[k]));
  const std::string title = args.has("title") ? args.get("title") : "navigation";
  bench::writeChart(out, {bench::navigationSummaryPanel(methods, title)},
                    std::max(480, 110 * static_cast<int>(methods.size())), 360);
  std::cout << "navigation summary: " << methods.size() << " methods -> " << out << '\n';
  return 0;
}

}  // namespace hybridnav::cli
