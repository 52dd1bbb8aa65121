#pragma once
// Running the pdrnav binary from integration tests, and reading numbers back from its --json.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace pdrnav::testing {

struct CliRun {
  int status = -1;      // exit code, -1 if it did not exit normally
  std::string output;   // stdout and stderr (stdout alone with a stderr_file)
};

inline CliRun run_cli_shell(const std::string& cmd);

// stderr_file: "" merges stderr into output; a path takes it there instead, so that output is
// what pdrnav wrote to stdout alone.
inline CliRun run_cli(const std::string& args, const std::string& stderr_file = "") {
  return run_cli_shell(std::string("'") + PDRNAV_CLI + "' " + args +
                       (stderr_file.empty() ? std::string(" 2>&1") : " 2>'" + stderr_file + "'"));
}

// Any shell command line (pipes, a pseudo-terminal through `script`); output is its stdout.
inline CliRun run_cli_shell(const std::string& cmd) {
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The number after the first "key": in our own flat --json output (NaN if absent).
inline double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::stod(json.substr(at + key.size() + 3));
}

// The three numbers of the first "key":[x,y,z] (NaN if absent).
inline std::array<double, 3> json_vector3(const std::string& json, const std::string& key) {
  std::array<double, 3> v{std::nan(""), std::nan(""), std::nan("")};
  auto at = json.find("\"" + key + "\":[");
  if (at == std::string::npos) return v;
  const char* p = json.c_str() + at + key.size() + 4;
  for (double& x : v) {
    char* end = nullptr;
    x = std::strtod(p, &end);
    if (end == p) break;  // not a number: the rest stay NaN
    p = end + 1;          // past the comma
  }
  return v;
}

}  // namespace pdrnav::testing
