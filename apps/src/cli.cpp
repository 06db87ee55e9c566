#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <cctype>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/world/numbers.hpp"
#include "limits.hpp"
#include "table.hpp"

namespace hybridnav::cli {

Args& Args::option(const std::string& name, const std::string& help, std::string fallback) {
  specs_[name] = {help, std::move(fallback), true};
  order_.push_back(name);
  return *this;
}

Args& Args::flag(const std::string& name, const std::string& help) {
  specs_[name] = {help, "", false};
  order_.push_back(name);
  return *this;
}

void Args::parse(int argc, char** argv, int first) {
  // CLI11 parses; the declared names are the only options, --help is declared like any flag.
  CLI::App app;
  app.set_help_flag();
  app.allow_extras(true);
  std::map<std::string, std::string> text;
  std::map<std::string, CLI::Option*> opts;
  for (const std::string& name : order_) {
    const Spec& spec = specs_.at(name);
    CLI::Option* opt = spec.takes_value ? app.add_option("--" + name, text[name])
                                        : app.add_flag("--" + name)->disable_flag_override();
    if (spec.takes_value) opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    opts[name] = opt;
  }
  for (const auto& [a, b] : exclusive_) opts.at(a)->excludes(opts.at(b));
  std::vector<std::string> args(argv + first, argv + argc);
  for (const std::string& a : args)  // a value given to a switch, named as such
    if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      const auto spec = specs_.find(a.substr(2, eq - 2));
      if (spec != specs_.end() && !spec->second.takes_value)
        throw UsageError("option --" + spec->first + " takes no value");
    }
  std::reverse(args.begin(), args.end());  // CLI11 consumes a reversed vector
  try {
    app.parse(args);
  } catch (const CLI::ExcludesError&) {
    for (const auto& [a, b] : exclusive_)
      if (opts.at(a)->count() && opts.at(b)->count())
        throw UsageError("--" + a + " and --" + b + " exclude each other");
    throw;
  } catch (const CLI::ArgumentMismatch& e) {  // "--name: 1 required TEXT missing"
    const std::string what = e.what();
    throw UsageError("option " + core::escaped(what.substr(0, what.find(':'))) + " needs a value");
  } catch (const CLI::ParseError& e) {
    throw UsageError(core::escaped(e.what()));
  }
  const std::vector<std::string> extras = app.remaining();
  if (!extras.empty()) {
    const std::string& x = extras.front();
    if (x.rfind("--", 0) == 0) {
      const std::string name =
          x.substr(2, x.find('=') == std::string::npos ? std::string::npos : x.find('=') - 2);
      throw UsageError("unknown option --" + core::escaped(name));
    }
    throw UsageError("unexpected argument " + core::quote(x));
  }
  for (const std::string& name : order_)
    if (opts.at(name)->count() > 1)
      throw UsageError("option --" + name + " is given " + std::to_string(opts.at(name)->count()) +
                       " times; give it once");
  for (const std::string& name : order_)
    if (opts.at(name)->count() > 0) values_[name] = specs_.at(name).takes_value ? text[name] : "";
}

Args& Args::exclusive(const std::string& a, const std::string& b) {
  if (!specs_.count(a) || !specs_.count(b))
    throw std::logic_error("Args::exclusive: declare --" + a + " and --" + b + " first");
  exclusive_.emplace_back(a, b);
  return *this;
}

bool Args::has(const std::string& name) const {
  return values_.count(name) > 0;
}

std::string Args::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  const auto spec = specs_.find(name);
  return spec == specs_.end() ? std::string() : spec->second.fallback;
}

std::string Args::require(const std::string& name) const {
  if (!has(name)) throw UsageError("missing required option --" + name);
  return get(name);
}

std::optional<std::string> outputFileProblem(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path();
  std::error_code ec;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec))
    return "folder " + core::quote(folder.string()) + " does not exist";
  if (file.empty() || !file.has_filename() || std::filesystem::is_directory(file, ec))
    return core::quote(file.string()) + " is a directory, not a file name";
  return std::nullopt;
}

void Args::requireOutputFolders(std::initializer_list<const char*> names) const {
  for (const char* name : names) {
    if (!has(name)) continue;
    if (const auto problem = outputFileProblem(get(name)))
      throw UsageError("option --" + std::string(name) + ": " + *problem);
    // A picture's name says its format: --png writes PNG bytes, --svg SVG.
    for (const std::string format : {"png", "svg"}) {
      if (name != format) continue;
      std::string ext = std::filesystem::path(get(name)).extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext != "." + format)
        throw UsageError("option --" + format + ": " + core::quote(get(name)) + " must end in ." +
                         format + " (the file is written as " + format + ")");
    }
  }
}

namespace {

std::string fmtNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// The value of option `name` as a finite number; UsageError otherwise.
double finiteValue(const std::string& name, const std::string& s) {
  const std::optional<double> v = world::parseDecimal(s);
  if (!v)
    throw UsageError("option --" + name + ": " + core::quote(s) +
                     " is not a finite decimal number");
  return *v;
}

}  // namespace

double Args::getDouble(const std::string& name, double lo, double hi) const {
  const std::string s = get(name);
  const double v = finiteValue(name, s);
  if (v < lo || v > hi)
    throw UsageError("option --" + name + " must be in [" + fmtNumber(lo) + ", " + fmtNumber(hi) +
                     "], got " + core::quote(s));
  return v;
}

double Args::getPositive(const std::string& name, double hi) const {
  const std::string s = get(name);
  const double v = finiteValue(name, s);
  if (!(v > 0.0) || v > hi)
    throw UsageError("option --" + name + " must be in (0, " + fmtNumber(hi) + "], got " +
                     core::quote(s));
  return v;
}

long Args::getInt(const std::string& name, long lo, long hi) const {
  const std::string s = get(name);
  const char* first = s.data() + (s.size() > 1 && s[0] == '+' ? 1 : 0);
  const char* last = s.data() + s.size();
  long v = 0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (first == last || end != last || (ec != std::errc() && ec != std::errc::result_out_of_range))
    throw UsageError("option --" + name + ": " + core::quote(s) + " is not an integer");
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    throw UsageError("option --" + name + " must be an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + core::quote(s));
  return v;
}

std::uint64_t Args::getSeed(const std::string& name) const {
  return static_cast<std::uint64_t>(getInt(name, 0, static_cast<long>(kMaxSeed)));
}

std::string Args::help() const {
  std::ostringstream out;
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.takes_value ? " VALUE" : "");
    if (left.size() < 26) left.resize(26, ' ');
    out << left << ' ' << s.help;
    if (!s.fallback.empty()) out << " (default " << s.fallback << ")";
    out << '\n';
  }
  return out.str();
}

void removeStaleTemporaries(const Args& args, std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (args.has(name)) core::removeStaleTemporaries(args.get(name));
}

}  // namespace hybridnav::cli

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace hybridnav::cli {
namespace {

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

bool Progress::enabled() {
  const char* forced = std::getenv("HYBRIDNAV_PROGRESS");
  return isatty(2) != 0 || (forced && std::string(forced) == "1");
}

Progress::Progress(std::string what, long total, std::string unit)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      tty_(isatty(2) != 0),
      on_(enabled()) {}

void Progress::update(long done, const std::string& detail) {
  if (!on_) return;
  const double now = nowSeconds();
  const bool warming = done < warmup_;
  if (!started_ || (!warming && !warm_done_)) {  // the pace counts from here
    base_done_ = done;
    base_time_ = now;
    started_ = true;
  }
  warm_done_ = warm_done_ || !warming;
  const long decile = total_ > 0 ? done * 10 / total_ : 10;
  const bool last = done >= total_;
  if (tty_ ? (!last && now - last_print_ < 0.5) : (decile == last_decile_ && !last)) return;
  last_decile_ = decile;
  last_print_ = now;
  const double elapsed = now - base_time_;
  const double rate = elapsed > 0.0 ? (done - base_done_) / elapsed : 0.0;
  std::string eta;
  if (last)
    eta = "done";
  else if (warming)
    eta = fmt("ETA after the warm-up (%ld %s)", warmup_, unit_.c_str());
  else if (rate > 0.0)
    eta = fmt("ETA %.0f s", (total_ - done) / rate);
  else
    eta = "ETA unknown";
  const std::string line = fmt("%s: %ld/%ld %s, %.1f %s/s, %s", what_.c_str(), done, total_,
                               unit_.c_str(), rate, unit_.c_str(), eta.c_str()) +
                           detail;
  if (tty_)
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (on_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace hybridnav::cli
