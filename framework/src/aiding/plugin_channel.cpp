#include "pdrnav/aiding/plugin_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace pdrnav {

PluginChannel::PluginChannel(int fd) : fd_(fd) {
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

PluginChannel::~PluginChannel() { close(); }

PluginChannel::PluginChannel(PluginChannel&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

PluginChannel& PluginChannel::operator=(PluginChannel&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

void PluginChannel::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

PluginChannel::Result PluginChannel::wait(short events, Deadline deadline) {
  for (;;) {
    int timeout_ms = -1;
    if (deadline) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(*deadline - Clock::now()).count();
      if (left <= 0) return Result::timeout;
      timeout_ms = static_cast<int>(std::min<long long>(left, 1 << 30));
    }
    pollfd p{fd_, events, 0};
    const int n = ::poll(&p, 1, timeout_ms);
    if (n > 0) return Result::ok;  // ready, or POLLHUP/POLLERR: the read or write says which
    if (n == 0) return Result::timeout;
    if (errno != EINTR) return Result::error;
  }
}

PluginChannel::Result PluginChannel::send_all(const std::byte* data, std::size_t size, Deadline deadline) {
  while (size > 0) {
    const ssize_t n = ::send(fd_, data, size, MSG_NOSIGNAL);
    if (n > 0) {
      data += n;
      size -= static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (const Result r = wait(POLLOUT, deadline); r != Result::ok) return r;
      continue;
    }
    return n < 0 && (errno == EPIPE || errno == ECONNRESET) ? Result::closed : Result::error;
  }
  return Result::ok;
}

PluginChannel::Result PluginChannel::receive_all(std::byte* data, std::size_t size, Deadline deadline) {
  while (size > 0) {
    const ssize_t n = ::recv(fd_, data, size, 0);
    if (n > 0) {
      data += n;
      size -= static_cast<std::size_t>(n);
      continue;
    }
    if (n == 0) return Result::closed;
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      if (const Result r = wait(POLLIN, deadline); r != Result::ok) return r;
      continue;
    }
    return errno == ECONNRESET ? Result::closed : Result::error;
  }
  return Result::ok;
}

PluginChannel::Result PluginChannel::send(std::uint32_t type, const void* payload, std::size_t size,
                                          Deadline deadline) {
  if (fd_ < 0) return Result::closed;
  if (size > kMaxPayload) return Result::error;
  std::uint32_t header[2] = {type, static_cast<std::uint32_t>(size)};
  if (const Result r = send_all(reinterpret_cast<const std::byte*>(header), sizeof header, deadline); r != Result::ok)
    return r;
  return send_all(static_cast<const std::byte*>(payload), size, deadline);
}

PluginChannel::Result PluginChannel::receive(std::uint32_t& type, std::vector<std::byte>& payload,
                                             Deadline deadline) {
  if (fd_ < 0) return Result::closed;
  std::uint32_t header[2] = {0, 0};
  if (const Result r = receive_all(reinterpret_cast<std::byte*>(header), sizeof header, deadline); r != Result::ok)
    return r;
  if (header[1] > kMaxPayload) return Result::error;
  type = header[0];
  payload.resize(header[1]);
  return receive_all(payload.data(), payload.size(), deadline);
}

}  // namespace pdrnav
