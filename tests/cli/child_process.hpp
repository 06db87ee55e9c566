#pragma once

// A `hybridnav` run in a child process that a test can kill with SIGKILL at a chosen moment.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace hybridnav::test {

class ChildProcess {
 public:
  /// \brief Starts `binary args...` in folder `cwd`; stdout goes nowhere, stderr to `err_log`.
  ChildProcess(const std::filesystem::path& binary, const std::vector<std::string>& args,
               const std::filesystem::path& cwd, const std::filesystem::path& err_log)
      : start_(std::chrono::steady_clock::now()) {
    std::vector<std::string> all = {binary.string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string dir = cwd.string(), log = err_log.string();
    pid_ = fork();
    if (pid_ == 0) {  // only async-signal-safe calls until exec
      const int null = open("/dev/null", O_WRONLY);
      const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (null < 0 || err < 0 || dup2(null, 1) < 0 || dup2(err, 2) < 0 || chdir(dir.c_str()) != 0)
        _exit(127);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~ChildProcess() {
    if (!done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// \brief Seconds since the start.
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// \brief Whether the process has ended (reaps it).
  bool finished() {
    if (done_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    record(status);
    return true;
  }
  /// \brief Waits until the process ends or `seconds` after its start have passed; true when
  /// it ended.
  bool waitUntil(double seconds) {
    while (!finished()) {
      if (elapsed() >= seconds) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return true;
  }
  /// \brief Waits for the end; the exit code, or 128 + signal.
  int wait() {
    if (!done_) {
      int status = 0;
      waitpid(pid_, &status, 0);
      record(status);
    }
    return code_;
  }
  /// \brief SIGKILL, then reaps; true when the signal reached a running process.
  bool kill9() {
    if (finished()) return false;
    kill(pid_, SIGKILL);
    wait();
    return code_ == 128 + SIGKILL;
  }

 private:
  void record(int status) {
    done_ = true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  pid_t pid_ = -1;
  bool done_ = false;
  int code_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hybridnav::test
