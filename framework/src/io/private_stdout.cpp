#include "pdrnav/io/private_stdout.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace pdrnav {

namespace {
// Shared by every open PrivateStdout: the real stdout, and how many streams use it.
int g_real_stdout = -1;
int g_users = 0;
}  // namespace

PrivateStdout::PrivateStdout() {
  if (g_users == 0) {
    std::fflush(stdout);  // what was written before goes out where it was meant to
    g_real_stdout = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 0);
    if (g_real_stdout < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
      if (g_real_stdout >= 0) ::close(g_real_stdout);
      g_real_stdout = -1;
      file_ = stdout;
      return;
    }
  }
  const int fd = ::fcntl(g_real_stdout, F_DUPFD_CLOEXEC, 0);
  file_ = fd >= 0 ? ::fdopen(fd, "w") : nullptr;
  if (!file_) {
    if (fd >= 0) ::close(fd);
    if (g_users == 0) {
      ::dup2(g_real_stdout, STDOUT_FILENO);
      ::close(g_real_stdout);
      g_real_stdout = -1;
    }
    file_ = stdout;
    return;
  }
  diverted_ = true;
  ++g_users;
}

PrivateStdout::~PrivateStdout() { close(); }

bool PrivateStdout::close() {
  if (!file_) return true;
  std::FILE* f = file_;
  file_ = nullptr;
  if (!diverted_) return std::fflush(f) == 0;
  bool ok = std::fflush(f) == 0;
  const int err = errno;
  std::fclose(f);
  if (--g_users == 0) {
    std::fflush(stdout);  // stray output of the run, to stderr where fd 1 points now
    ::dup2(g_real_stdout, STDOUT_FILENO);
    ::close(g_real_stdout);
    g_real_stdout = -1;
  }
  errno = err;
  return ok;
}

}  // namespace pdrnav
