#pragma once
// A pdrnav process running beside the test (a live node, a replay, a console): started with
// its output in files, waited for with a timeout, killed with the test if still running, so a
// networked test can never hang the suite.
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace pdrnav::testing {

class ChildProcess {
 public:
  // argv[0] is the program; stdout and stderr go to the files ("" = /dev/null); cpu >= 0 pins
  // it to that core (as taskset -c would: benchmarks).
  ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_file, const std::string& stderr_file = "",
               int cpu = -1)
      : stdout_file_(stdout_file) {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        if (::sched_setaffinity(0, sizeof(set), &set) != 0) ::_exit(126);
      }
      redirect(stdout_file, STDOUT_FILENO);
      redirect(stderr_file, STDERR_FILENO);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~ChildProcess() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool running() const { return pid_ > 0 && !exited_; }
  pid_t pid() const { return pid_; }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }
  // Waits up to timeout_s; true if it exited (exit_code() then set, -1 if killed by a signal).
  bool wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (running()) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        code_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        break;
      }
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  int exit_code() const { return code_; }
  std::string output() const { return read_file(stdout_file_); }

  static std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  static void redirect(const std::string& file, int fd) {
    const int f = ::open(file.empty() ? "/dev/null" : file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (f >= 0) {
      ::dup2(f, fd);
      ::close(f);
    }
  }
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
  std::string stdout_file_;
};

}  // namespace pdrnav::testing
