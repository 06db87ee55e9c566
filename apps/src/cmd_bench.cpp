// `hybridnav td3-bench` and `hybridnav gemm-bench`: the update's throughput and the float
// GEMM kernels on the update's own products.
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/algorithms/td3_bench.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/nn/blas.hpp"
#include "hybridnav/nn/gemm_bench.hpp"
#include "json.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {
namespace {

/// Comma-separated integers in [1, hi], at most `most` of them, for option `option` whose
/// values are `what`s; UsageError naming the option and the bad item otherwise.
std::vector<int> parsePositiveList(const std::string& spec, const std::string& option,
                                   const std::string& what, long hi, std::size_t most) {
  std::vector<int> out;
  std::stringstream s(spec);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || v < 1 || v > hi)
      throw UsageError("--" + option + ": " + core::quote(item) + " is not a " + what + " in [1, " +
                       std::to_string(hi) + "]");
    out.push_back(static_cast<int>(v));
  }
  if (out.empty() || out.size() > most)
    throw UsageError("--" + option + ": give 1 to " + std::to_string(most) + " " + what + "s");
  return out;
}

std::vector<int> parseWidths(const std::string& spec) {
  return parsePositiveList(spec, "hidden", "layer width", nn::kMaxLayerWidth, 64);
}

/// Comma-separated minibatch sizes in [1, kMaxBatchSize].
std::vector<int> parseBatches(const std::string& spec) {
  return parsePositiveList(spec, "batch", "batch size", learning::kMaxBatchSize, 8);
}

/// The kernels built in and loadable here, comma separated.
std::string kernelList() {
  std::string list;
  for (const std::string& k : nn::gemmKernels()) list += (list.empty() ? "" : ", ") + k;
  return list;
}

/// The kernels to time: "all" (every one built and loadable) or a comma list of names.
std::vector<std::string> parseKernels(const std::string& spec) {
  if (spec == "all") return nn::gemmKernels();
  std::vector<std::string> out;
  std::stringstream s(spec);
  std::string item;
  while (std::getline(s, item, ',')) {
    nn::setGemmKernel(item);  // InputError naming it and the available ones
    out.push_back(item);
  }
  if (out.empty()) throw UsageError("--kernels: name at least one kernel");
  return out;
}

std::string shapeText(const nn::GemmShape& s) {
  return std::to_string(s.m) + "x" + std::to_string(s.n) + "x" + std::to_string(s.k) + " " +
         (s.trans_a ? "T" : "N") + (s.trans_b ? "T" : "N");
}

/// One minibatch size: every product's rate per kernel and the update mix.
struct BatchTiming {
  int batch = 0;
  std::vector<nn::GemmShape> shapes;
  std::map<std::string, std::vector<double>> rates;  // kernel -> rate per shape
  std::map<std::string, double> mix;
};

std::string describe(const std::string& kernel) {
  const std::string previous = nn::gemmKernel();
  nn::setGemmKernel(kernel);
  const std::string text = nn::gemmKernelDescription();
  nn::setGemmKernel(previous);
  return text;
}

Json rateObject(const std::vector<std::string>& kernels,
                const std::map<std::string, double>& rate) {
  Json o = Json::object();
  for (const std::string& k : kernels) o.set(k, rate.at(k));
  return o;
}

void printGemmJson(const std::vector<std::string>& kernels, const std::vector<BatchTiming>& timings,
                   const std::map<std::string, double>& square_rate, int side) {
  Json ks = Json::array();
  for (const std::string& k : kernels)
    ks.push(Json::object().set("name", k).set("description", describe(k)));
  Json bs = Json::array();
  for (const BatchTiming& t : timings) {
    Json shapes = Json::array();
    for (std::size_t i = 0; i < t.shapes.size(); ++i) {
      const nn::GemmShape& s = t.shapes[i];
      std::map<std::string, double> rate;
      for (const std::string& k : kernels) rate[k] = t.rates.at(k)[i];
      shapes.push(Json::object()
                      .set("product", s.role)
                      .set("m", s.m)
                      .set("n", s.n)
                      .set("k", s.k)
                      .set("trans_a", s.trans_a)
                      .set("trans_b", s.trans_b)
                      .set("per_update", s.per_update)
                      .set("gflops", rateObject(kernels, rate)));
    }
    bs.push(Json::object()
                .set("batch", t.batch)
                .set("products", shapes)
                .set("update_mix_gflops", rateObject(kernels, t.mix)));
  }
  std::cout << Json::object()
                   .set("kernels", ks)
                   .set("batches", bs)
                   .set("square", side)
                   .set("square_gflops", rateObject(kernels, square_rate))
                   .report()
            << '\n';
}

/// The best rate of a row and the kernel that reached it.
std::string best(const std::vector<std::string>& kernels,
                 const std::function<double(const std::string&)>& rate) {
  std::string name = kernels.front();
  for (const std::string& k : kernels)
    if (rate(k) > rate(name)) name = k;
  return fmt("%.1f", rate(name)) + " " + name;
}

int printGemmBench(const std::vector<std::string>& kernels, const std::vector<BatchTiming>& timings,
                   const std::map<std::string, double>& square_rate, int side, bool json) {
  if (json) {
    printGemmJson(kernels, timings, square_rate, side);
    return 0;
  }
  std::cout << "float GEMM, one thread, GFLOP/s\n";
  for (const std::string& k : kernels) std::cout << "  " << k << ": " << describe(k) << '\n';
  std::vector<std::string> header{"batch", "product", "m x n x k", "per update"};
  header.insert(header.end(), kernels.begin(), kernels.end());
  header.push_back("best");
  Table table(header);
  for (const BatchTiming& t : timings) {
    for (std::size_t i = 0; i < t.shapes.size(); ++i) {
      const nn::GemmShape& s = t.shapes[i];
      std::vector<std::string> row{std::to_string(t.batch), s.role, shapeText(s),
                                   fmt("%.1f", s.per_update)};
      for (const std::string& k : kernels) row.push_back(fmt("%.1f", t.rates.at(k)[i]));
      row.push_back(best(kernels, [&](const std::string& k) { return t.rates.at(k)[i]; }));
      table.add(row);
    }
    std::vector<std::string> row{std::to_string(t.batch), "update mix", "", ""};
    for (const std::string& k : kernels) row.push_back(fmt("%.1f", t.mix.at(k)));
    row.push_back(best(kernels, [&](const std::string& k) { return t.mix.at(k); }));
    table.add(row);
  }
  std::vector<std::string> row{"", "square", std::to_string(side) + "^3 NN", ""};
  for (const std::string& k : kernels) row.push_back(fmt("%.1f", square_rate.at(k)));
  row.push_back(best(kernels, [&](const std::string& k) { return square_rate.at(k); }));
  table.add(row);
  table.print();
  return 0;
}

}  // namespace

int runGemmBench(int argc, char** argv) {
  Args args;
  args.option("hidden", "hidden widths of actor and critics", "800,600")
      .option("batch", "minibatch sizes, comma separated", "40,256")
      .option("obs", "observation size", "24")
      .option("action", "action size", "2")
      .option("kernels", "kernels to time: all, or names from the list below", "all")
      .option("seconds", "minimum timed duration per product and kernel (s)", "0.25")
      .option("square", "side of the square product timed as each kernel's large-GEMM rate", "1024")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav gemm-bench [--hidden 800,600] [--batch 40,256] [--kernels all] "
                 "[--json]\n\nTimes every float GEMM kernel of this build on the distinct "
                 "matrix products of one TD3\nupdate (actor obs-hidden-action, critics "
                 "(obs+action)-hidden-1, transposes as the networks\nissue them), one thread, "
                 "cache-hot operands. 'update mix' is the mix's FLOPs over the time its\n"
                 "products take; 'best' is the machine's single-core rate for that product.\n"
                 "Kernels here: "
              <<
        [] {
          std::string list;
          for (const std::string& k : nn::gemmKernels()) list += (list.empty() ? "" : ", ") + k;
          return list;
        }() << "\n\n"
              << args.help();
    return 0;
  }
  const std::vector<int> hidden = parseWidths(args.get("hidden"));
  const std::vector<int> batches = parseBatches(args.get("batch"));
  const long obs = args.getInt("obs", 1, learning::kMaxObservationDim);
  const long action = args.getInt("action", 1, learning::kMaxActionDim);
  const double seconds = args.getPositive("seconds", kMaxBenchSeconds);
  const long square = args.getInt("square", 16, 4096);
  const std::vector<std::string> kernels = parseKernels(args.get("kernels"));

  std::vector<BatchTiming> timings;
  for (int batch : batches) {
    BatchTiming t;
    t.batch = batch;
    t.shapes = nn::td3UpdateShapes(static_cast<int>(obs), hidden, static_cast<int>(action), batch);
    for (const std::string& k : kernels) {
      for (const nn::GemmShape& s : t.shapes)
        t.rates[k].push_back(nn::gemmShapeGflops(k, s, seconds));
      t.mix[k] = nn::mixGflops(t.shapes, t.rates[k]);
    }
    timings.push_back(std::move(t));
  }
  const int side = static_cast<int>(square);
  const nn::GemmShape big{"square", false, false, side, side, side, 1.0};
  std::map<std::string, double> square_rate;
  for (const std::string& k : kernels) square_rate[k] = nn::gemmShapeGflops(k, big, seconds);
  return printGemmBench(kernels, timings, square_rate, side, args.has("json"));
}

int runTd3Bench(int argc, char** argv) {
  Args args;
  args.option("hidden", "hidden widths of actor and critics", "400,300")
      .option("batch", "minibatch size", "256")
      .option("obs", "observation size", "24")
      .option("action", "action size", "2")
      .option("seconds", "minimum timed duration (s)", "2")
      .option("kernel", "float GEMM kernel: auto (the build's fastest) or one of " + kernelList() +
                            " (default: $HYBRIDNAV_GEMM, else auto)")
      .flag("json", "print one JSON object")
      .flag("help", "show this help");
  args.parse(argc, argv, 1);
  if (args.has("help")) {
    std::cout << "usage: hybridnav td3-bench [--hidden 400,300] [--batch 256] [--obs 24] "
                 "[--json]\n\nTimes full TD3 gradient updates (sample a minibatch, twin critic "
                 "steps, delayed actor\nstep and Polyak averaging) with actor obs-hidden-action "
                 "and critics (obs+action)-hidden-1.\nOne BLAS thread unless "
                 "OPENBLAS_NUM_THREADS says otherwise.\n\n"
              << args.help();
    return 0;
  }
  if (args.has("kernel")) nn::setGemmKernel(args.get("kernel"));
  const std::vector<int> hidden = parseWidths(args.get("hidden"));
  const long batch = args.getInt("batch", 1, learning::kMaxBatchSize);
  const long obs = args.getInt("obs", 1, learning::kMaxObservationDim);
  const long action = args.getInt("action", 1, learning::kMaxActionDim);
  const double seconds = args.getPositive("seconds", kMaxBenchSeconds);
  const learning::Td3BenchResult r = learning::td3Bench(
      static_cast<int>(obs), hidden, static_cast<int>(batch), seconds, static_cast<int>(action));
  std::string arch = std::to_string(obs);
  for (int h : hidden) {
    arch += '-';
    arch += std::to_string(h);
  }
  arch += '-';
  arch += std::to_string(action);
  if (args.has("json")) {
    Json widths = Json::array();
    for (int h : hidden) widths.push(h);
    std::cout << Json::object()
                     .set("obs", obs)
                     .set("hidden", widths)
                     .set("action", action)
                     .set("batch", batch)
                     .set("updates_per_s", r.updates_per_second)
                     .set("updates", static_cast<long>(r.updates))
                     .set("seconds", r.seconds)
                     .set("gflops", r.gflops)
                     .set("blas_core", r.blas_core)
                     .set("gemm_kernel", r.gemm_kernel)
                     .set("blas_threads", r.blas_threads)
                     .report()
              << '\n';
    return 0;
  }
  std::cout << "TD3 updates, actor " << arch << ", twin critics, batch " << batch << ", "
            << r.blas_threads << " thread(s), float products on " << r.gemm_kernel << '\n';
  Table t({"what", "value", "unit"});
  t.add({"updates", fmt("%.0f", r.updates_per_second), "updates/s"});
  t.add({"matrix products", fmt("%.1f", r.gflops), "GFLOP/s"});
  t.print();
  return 0;
}

}  // namespace hybridnav::cli
