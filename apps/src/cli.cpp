#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "hybridnav/world/atomic_file.hpp"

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
  for (int k = first; k < argc; ++k) {
    std::string a = argv[k];
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const auto it = specs_.find(name);
    if (it == specs_.end()) throw UsageError("unknown option --" + name);
    if (it->second.takes_value && !inline_value) {
      if (k + 1 >= argc) throw UsageError("option --" + name + " needs a value");
      value = argv[++k];
    } else if (!it->second.takes_value && inline_value) {
      throw UsageError("option --" + name + " takes no value");
    }
    values_[name] = value;
  }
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

void Args::requireOutputFolders(std::initializer_list<const char*> names) const {
  for (const char* name : names) {
    if (!has(name)) continue;
    const std::filesystem::path folder = std::filesystem::path(get(name)).parent_path();
    std::error_code ec;
    if (!folder.empty() && !std::filesystem::is_directory(folder, ec))
      throw UsageError("option --" + std::string(name) + ": folder '" + folder.string() +
                       "' does not exist");
  }
}

double Args::getDouble(const std::string& name) const {
  const std::string s = get(name);
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v))
    throw UsageError("option --" + name + ": '" + s + "' is not a finite number");
  return v;
}

long Args::getInt(const std::string& name) const {
  const std::string s = get(name);
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty())
    throw UsageError("option --" + name + ": '" + s + "' is not an integer");
  return v;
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
    if (args.has(name)) world::removeStaleTemporaries(args.get(name));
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

Progress::Progress(std::string what, long total, std::string unit)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      tty_(isatty(2) != 0),
      start_(nowSeconds()) {}

void Progress::update(long done) {
  const double elapsed = nowSeconds() - start_;
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  const double eta = rate > 0.0 ? (total_ - done) / rate : 0.0;
  const long decile = total_ > 0 ? done * 10 / total_ : 10;
  if (!tty_ && decile == last_decile_) return;
  last_decile_ = decile;
  std::fprintf(stderr, "%s%s: %ld/%ld %s, %.1f %s/s, ETA %.0f s%s", tty_ ? "\r" : "", what_.c_str(),
               done, total_, unit_.c_str(), rate, unit_.c_str(), eta, tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace hybridnav::cli
