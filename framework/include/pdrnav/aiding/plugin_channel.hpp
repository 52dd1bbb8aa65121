#pragma once
// One end of the socketpair between the host and an isolated plugin's child process: framed
// messages (u32 type, u32 payload size, payload) with a deadline on every transfer, which is
// what the watchdog of an isolated instance is made of. Sends never raise SIGPIPE
// (MSG_NOSIGNAL), so a dead child is an error code, not a dead host.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace pdrnav {

class PluginChannel {
 public:
  using Clock = std::chrono::steady_clock;
  // nullopt: wait as long as it takes (the child side: its parent is the watchdog).
  using Deadline = std::optional<Clock::time_point>;
  enum class Result { ok, timeout, closed, error };

  // A frame larger than this is a protocol error (the largest real one is a long stride's
  // samples: 65536 x 144 bytes).
  static constexpr std::uint32_t kMaxPayload = 64u << 20;

  PluginChannel() = default;
  explicit PluginChannel(int fd);  // takes ownership; made non-blocking
  ~PluginChannel();
  PluginChannel(PluginChannel&& other) noexcept;
  PluginChannel& operator=(PluginChannel&& other) noexcept;
  PluginChannel(const PluginChannel&) = delete;
  PluginChannel& operator=(const PluginChannel&) = delete;

  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void close();

  Result send(std::uint32_t type, const void* payload, std::size_t size, Deadline deadline);
  // closed: the peer closed the channel before a whole frame arrived; error: also an
  // oversized frame.
  Result receive(std::uint32_t& type, std::vector<std::byte>& payload, Deadline deadline);

 private:
  Result send_all(const std::byte* data, std::size_t size, Deadline deadline);
  Result receive_all(std::byte* data, std::size_t size, Deadline deadline);
  Result wait(short events, Deadline deadline);

  int fd_ = -1;
};

}  // namespace pdrnav
