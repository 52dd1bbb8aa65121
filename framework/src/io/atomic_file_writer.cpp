#include "pdrnav/io/atomic_file_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& tmp, const char* what, int fd = -1) {
  const int err = errno;
  if (fd >= 0) ::close(fd);
  if (!tmp.empty()) ::unlink(tmp.c_str());
  throw InputError(path, 0, std::string(what) + ": " + std::strerror(err));
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  // O_EXCL: never write through a file (or a symlink) someone else left under that name.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "", "cannot write");
  for (std::size_t done = 0; done < content.size();) {
    const ::ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path, tmp, "write failed", fd);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail(path, tmp, "fsync failed", fd);
  if (::close(fd) != 0) fail(path, tmp, "write failed");
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(path, tmp, "cannot replace");
  // The rename itself reaches the disk with the folder's entry.
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace pdrnav
