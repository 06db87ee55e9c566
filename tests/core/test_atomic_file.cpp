// Atomic writes and the clean-up of temporaries that killed writers leave behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "world/loader_fixtures.hpp"

using namespace hybridnav;
using test::TempDir;
namespace fs = std::filesystem;

namespace {

/// A process id that is certainly not running: a child that has exited and been reaped.
long deadPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

}  // namespace

TEST(AtomicFile, TemporaryIsAHiddenSiblingNamedAfterTargetAndProcess) {
  const fs::path t = core::temporaryPath("runs/policy.safetensors");
  EXPECT_EQ(t, fs::path("runs") / (".policy.safetensors.tmp" + std::to_string(getpid())));
  EXPECT_EQ(core::temporaryPath("a.csv").parent_path(), fs::path());
}

TEST(AtomicFile, RemovesOnlyStaleTemporariesOfTheTarget) {
  const TempDir dir;
  const std::string dead = std::to_string(deadPid());
  const std::string live = std::to_string(getppid());  // the process that started this test
  const std::string own = std::to_string(getpid());
  const fs::path target = dir.path() / "ckpt.safetensors";
  const std::set<std::string> stale = {
      ".ckpt.safetensors.tmp" + dead, ".ckpt.safetensors.tmp" + dead + "-journal",
      ".ckpt.safetensors.tmp4294967296",  // beyond any process id
  };
  const std::set<std::string> kept = {
      "ckpt.safetensors",
      ".ckpt.safetensors.tmp" + live,  // a writer that still runs
      ".ckpt.safetensors.tmp" + own,
      ".ckpt.safetensors.tmp" + live + "-journal",
      ".ckpt.safetensors.tmp",        // no process id
      ".ckpt.safetensors.tmp12x",     // not a process id
      ".ckpt.safetensors.tmp-5",      // not a process id
      "ckpt.safetensors.tmp" + dead,  // not hidden: not our pattern
      ".ckpt.safetensors.bak" + dead,
      ".other.safetensors.tmp" + dead,  // another target's
      ".ckpt.safetensors.tmp" + dead + "-wal",
  };
  for (const auto& name : stale) dir.write(name, "x");
  for (const auto& name : kept) dir.write(name, "x");
  const std::string folder = ".ckpt.safetensors.tmp" + std::to_string(deadPid());
  fs::create_directory(dir.path() / folder);  // a folder is never removed

  EXPECT_EQ(core::removeStaleTemporaries(target), stale.size());
  std::set<std::string> want = kept;
  want.insert(folder);
  EXPECT_EQ(filesIn(dir.path()), want);
  EXPECT_EQ(core::removeStaleTemporaries(target), 0u);
}

TEST(AtomicFile, LegacyTemporaryFileIsRemoved) {
  const TempDir dir;
  dir.write("map.bt.tmp", "half a tree");
  dir.write("map.bt", "old");
  EXPECT_EQ(core::removeStaleTemporaries(dir.path() / "map.bt"), 1u);
  EXPECT_EQ(filesIn(dir.path()), std::set<std::string>{"map.bt"});
}

TEST(AtomicFile, WriteReplacesTheTargetAndCleansUp) {
  const TempDir dir;
  const fs::path target = dir.path() / "log.csv";
  dir.write("log.csv", "old");
  dir.write(".log.csv.tmp" + std::to_string(deadPid()), "partial");
  core::writeFileAtomic(target, "new contents");
  EXPECT_EQ(core::readFile(target), "new contents");
  EXPECT_EQ(filesIn(dir.path()), std::set<std::string>{"log.csv"});
  EXPECT_THROW(core::writeFileAtomic(dir.path() / "missing" / "x.csv", "x"), core::InputError);
}

TEST(AtomicFile, ATargetInTheWorkingDirectory) {
  const TempDir dir;
  const fs::path before = fs::current_path();
  fs::current_path(dir.path());
  dir.write(".here.txt.tmp" + std::to_string(deadPid()), "partial");
  EXPECT_EQ(core::removeStaleTemporaries("here.txt"), 1u);
  core::writeFileAtomic("here.txt", "x");
  fs::current_path(before);
  EXPECT_EQ(filesIn(dir.path()), std::set<std::string>{"here.txt"});
}

/// The message of the InputError `f` throws ("" when it throws none).
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadFile, RefusesWhatIsNotARegularFileBeforeReading) {
  TempDir dir;
  EXPECT_NE(errorOf([&] { core::readFile(dir.path()); }).find("is a directory"), std::string::npos);
  // /dev/zero and /dev/urandom never end: a read without a check would never return.
  EXPECT_NE(errorOf([] { core::readFile("/dev/zero"); }).find("is a character device"),
            std::string::npos);
  EXPECT_NE(errorOf([] { core::readFile("/dev/urandom"); }).find("character device"),
            std::string::npos);
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(errorOf([&] { core::readFile(fifo); }).find("is a FIFO"), std::string::npos);
  EXPECT_NE(errorOf([&] { core::readFile(dir.path() / "absent"); }).find("cannot open file"),
            std::string::npos);
}

TEST(ReadFile, ChecksTheSizeBeforeReading) {
  TempDir dir;
  const fs::path big = dir.path() / "sparse.yaml";
  // A 6 GiB sparse file: refused from its size alone, nothing is read.
  { std::ofstream(big).put('x'); }
  fs::resize_file(big, std::uintmax_t{6} << 30);
  EXPECT_NE(
      errorOf([&] {
        core::readFile(big);
      }).find("is too large (6442450944 bytes, limit " + std::to_string(core::kMaxReadBytes) + ")"),
      std::string::npos);
  const fs::path small = dir.path() / "small.txt";
  core::writeFileAtomic(small, "0123456789");
  EXPECT_EQ(core::readFile(small, 10), "0123456789");  // the limit is inclusive
  EXPECT_NE(errorOf([&] { core::readFile(small, 9); }).find("limit 9"), std::string::npos);
}
