#pragma once
// A HeadingAid whose plugin runs in a child process of its own (aiding.instances.NAME.isolation:
// process): whatever the plugin does - segfault, abort, exit(), an endless loop, printf - the
// host survives it. The child is forked at load time and makes the real PluginHeadingAid
// (dlopen, ABI checks, create) itself, so third-party code never runs in the host process.
// Each call (seed, set_active, on_footfall) is one request over a socketpair with the ABI
// structs as they are, and one reply: the raw pdrnav_heading_output (validated here, in the
// host, by validate_plugin_output), preceded by the plugin's log lines in order.
//
// Watchdog: every call must be answered within `timeout`. A child that crashes, exits, hangs
// (then SIGKILLed) or garbles the protocol disables the instance: from then on it says
// nothing (kind none, status "disabled: ..."), disabled_reason() says what happened and
// where, and one warning goes to the log sink. A plugin that *reports* an error (PDRNAV_ERROR,
// a broken output contract) is still a PluginError, exactly as in-process: the child lives.
//
// Create failures come back as the exception the child caught (PluginError or ConfigError,
// the same message as in-process); a child that dies or hangs in create is a PluginError.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pdrnav/aiding/heading_aid.hpp"
#include "pdrnav/aiding/plugin_channel.hpp"
#include "pdrnav/aiding/plugin_heading_aid.hpp"
#include "pdrnav/aiding/plugin_log_sink.hpp"

namespace pdrnav {

class IsolatedHeadingAid final : public HeadingAid {
 public:
  // Runs in the child only: opens the library and creates the instance (throwing what the
  // in-process path throws). `log` is the child's sink, which forwards to the host.
  using Factory = std::function<std::unique_ptr<PluginHeadingAid>(PluginLogSink log)>;
  static constexpr std::chrono::milliseconds kDefaultTimeout{2000};

  // Forks. The calling process must be single-threaded (fork copies only the calling thread:
  // a lock held by another one would stay locked in the child); pdrnav loads its aids before
  // it starts anything else, and before it opens its outputs.
  IsolatedHeadingAid(std::string instance_name, Factory make, PluginLogSink log,
                     std::chrono::milliseconds timeout = kDefaultTimeout);
  ~IsolatedHeadingAid() override;
  IsolatedHeadingAid(const IsolatedHeadingAid&) = delete;
  IsolatedHeadingAid& operator=(const IsolatedHeadingAid&) = delete;

  const std::string& instance_name() const override { return name_; }
  const std::string& type() const override { return type_; }
  void seed(double fused_heading_rad, double variance_rad2) override;
  void set_active(bool active) override;
  HeadingOutput on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                            double fused_heading_rad, double fused_variance_rad2, bool fused_absolute) override;
  std::string disabled_reason() const override { return disabled_; }

  // The child's pid while it runs, -1 once it has been reaped.
  pid_t child_pid() const { return pid_; }

 private:
  // One request and its reply; false when the instance is (now) disabled.
  bool call(std::uint32_t op, const void* data, std::size_t size, const std::string& when);
  // Waits for the child's reply frames until a terminal one; false when disabled meanwhile.
  bool await_reply(PluginChannel::Deadline deadline, const std::string& when, bool in_create);
  void forward_log(const std::vector<std::byte>& payload) const;
  [[noreturn]] void throw_child_error(std::uint32_t type) const;
  void disable(const std::string& what, const std::string& when);
  // A send or receive that failed: a timeout kills the child (`hung`), anything else means it
  // is gone and is reaped; either way the instance is disabled.
  void lose_child(PluginChannel::Result r, const std::string& hung, const std::string& when);
  // Waits for the child (killing it first, or after a short grace), "crashed (Aborted)".
  std::string reap(bool kill_first);
  std::string when_between_footfalls(const char* call) const;
  HeadingOutput disabled_output() const;

  std::string name_;
  std::string type_;
  PluginLogSink log_;
  std::chrono::milliseconds timeout_;
  PluginChannel channel_;
  pid_t pid_ = -1;
  std::string disabled_;
  std::uint64_t footfalls_ = 0;   // calls made, to say "after footfall N" for seed/set_active
  std::uint64_t last_index_ = 0;
  bool creating_ = true;
  std::vector<std::byte> request_;  // reused: no allocation per footfall once grown
  std::vector<std::byte> reply_;
  std::vector<pdrnav_imu_sample> samples_;
};

}  // namespace pdrnav
