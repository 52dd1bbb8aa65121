#pragma once
// One plugin instance in a child process of its own: the machinery shared by every isolated
// plugin kind (IsolatedHeadingAid, IsolatedContextClassifier), which are thin adapters over it
// (their common part: IsolatedPlugin, at the end).
//
// At construction the process forks; the child sets itself up (dies with the host, default
// fault signals, stdout onto stderr, only its channel and stdio open), makes the instance
// through the adapter's factory (dlopen, ABI checks, create: third-party code never runs in
// the host) and then serves requests until the host closes the channel, each one handed to
// the adapter's child-side Handler. Every call is one request frame over a socketpair and one
// terminal reply frame, preceded by the plugin's log lines in order (forwarded to the host's
// sink as they come).
//
// Watchdog: every call must be answered within `timeout`. A child that crashes, exits, hangs
// (then SIGKILLed) or garbles the protocol disables the instance: call() returns false from
// then on, disabled_reason() says what happened and where ("crashed (Segmentation fault) at
// footfall 40 (t = 20 s)"), and one warning goes to the log sink: "disabled: <reason>;
// <consequence>". A plugin that *reports* an error (PDRNAV_ERROR, a broken contract) comes
// back as the PluginError the child caught, exactly as in-process: the child lives.
//
// Create failures come back as the exception the child caught (PluginError or ConfigError,
// the same message as in-process); a child that dies or hangs in create is a PluginError.
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_channel.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/aiding/plugin_log_sink.hpp"
#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav {

class IsolatedPluginProcess {
 public:
  static constexpr std::chrono::milliseconds kDefaultTimeout{2000};
  // Request types an adapter may use; 10 and up are the machinery's own.
  static constexpr std::uint32_t kFirstReservedType = 10;

  // What the instance is, for messages.
  struct Kind {
    const char* role;         // PluginError's role: "heading aid", "context classifier"
    const char* consequence;  // after the warning of a disabled instance: "the run goes on without it"
  };

  // The child side of an adapter: lives in the child only, around the created instance.
  class Handler {
   public:
    virtual ~Handler() = default;
    // The plugin's type (its descriptor's name), sent to the host once created.
    virtual const std::string& type() const = 0;
    // Serves one request: `reply` (empty when called) is the payload of the answer. False
    // for a malformed request. Throws what the instance's calls throw (PluginError).
    virtual bool serve(std::uint32_t type, std::span<const std::byte> request, std::vector<std::byte>& reply) = 0;
  };
  // Runs in the child only: opens the library and creates the instance (throwing what the
  // in-process path throws). `log` is the child's sink, which forwards to the host.
  using Factory = std::function<std::unique_ptr<Handler>(PluginLogSink log)>;
  // A Handler over a created Plugin (PluginHeadingAid, PluginContextClassifier): the adapter's
  // child side derives from it and implements serve().
  template <class Plugin>
  class HandlerFor;

  // Forks. The calling process must be single-threaded (fork copies only the calling thread:
  // a lock held by another one would stay locked in the child); pdrnav loads its plugins
  // before it starts anything else, and before it opens its outputs.
  IsolatedPluginProcess(std::string instance_name, Kind kind, const Factory& make, PluginLogSink log,
                        std::chrono::milliseconds timeout = kDefaultTimeout);
  ~IsolatedPluginProcess();
  IsolatedPluginProcess(const IsolatedPluginProcess&) = delete;
  IsolatedPluginProcess& operator=(const IsolatedPluginProcess&) = delete;

  const std::string& instance_name() const { return name_; }
  const std::string& type() const { return type_; }
  bool disabled() const { return !disabled_.empty(); }
  const std::string& disabled_reason() const { return disabled_; }
  // The child's pid while it runs, -1 once it has been reaped.
  pid_t child_pid() const { return pid_; }

  // One request and its reply (then in reply()); false when the instance is (now) disabled.
  // `when` ends the reason of a disable: "at footfall 3 (t = 1.5 s)".
  bool call(std::uint32_t type, const void* data, std::size_t size, const std::string& when);
  const std::vector<std::byte>& reply() const { return reply_; }
  // The last reply as one T; a reply of another size disables the instance (and kills the
  // child): false.
  template <class T>
  bool reply_as(T& out, const std::string& when) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (!reply_of_size(sizeof out, when)) return false;
    std::memcpy(&out, reply_.data(), sizeof out);
    return true;
  }
  // A broken contract found in the host (the reply validated): PluginError "(type) what",
  // naming the instance with its role.
  [[noreturn]] void fail(const std::string& what) const;

 private:
  bool reply_of_size(std::size_t size, const std::string& when);
  // Waits for the child's reply frames until a terminal one; false when disabled meanwhile.
  bool await_reply(PluginChannel::Deadline deadline, const std::string& when);
  void forward_log(const std::vector<std::byte>& payload) const;
  [[noreturn]] void throw_child_error(std::uint32_t type) const;
  void disable(const std::string& what, const std::string& when);
  // A send or receive that failed: a timeout kills the child (`hung`), anything else means it
  // is gone and is reaped; either way the instance is disabled.
  void lose_child(PluginChannel::Result r, const std::string& hung, const std::string& when);
  // Waits for the child (killing it first, or after a short grace), "crashed (Aborted)".
  std::string reap(bool kill_first);

  std::string name_;
  std::string type_;
  Kind kind_;
  PluginLogSink log_;
  std::chrono::milliseconds timeout_;
  PluginChannel channel_;
  pid_t pid_ = -1;
  std::string disabled_;
  bool creating_ = true;
  std::vector<std::byte> reply_;
};

// The adapters' request encoding: ABI structs as they are (both ends are one build), texts
// as u32 size + bytes + NUL (so the child can point into its buffer), a stride as the
// pdrnav_footfall, u64 count and the pdrnav_imu_samples.
namespace wire {

inline void append(std::vector<std::byte>& b, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::byte*>(data);
  b.insert(b.end(), p, p + size);
}
template <class T>
void append(std::vector<std::byte>& b, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  append(b, &v, sizeof v);
}
void append_text(std::vector<std::byte>& b, std::string_view s);
void append_stride(std::vector<std::byte>& b, const pdrnav_footfall& footfall,
                   const std::vector<pdrnav_imu_sample>& samples);

// Reads a request, bounds-checked: every read says whether it fitted.
class Reader {
 public:
  explicit Reader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  bool read(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (remaining() < sizeof v) return false;
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return true;
  }
  // A text written by append_text, in the request's buffer; nullptr when malformed.
  const char* text();
  std::size_t remaining() const { return bytes_.size() - at_; }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};

// Aid reports: u32 count, then per report int32 active, text instance name, text type,
// pdrnav_heading_output. Read back into `out`, pointing into it and the request's buffer;
// false when malformed (a garbled count allocates nothing).
void append_aid_reports(std::vector<std::byte>& b, std::span<const AidReport> reports);
bool read_aid_reports(Reader& in, AbiAidReports& out);

// A stride read back in the child (its buffers reused from one request to the next).
struct Stride {
  pdrnav_footfall footfall{};
  std::vector<pdrnav_imu_sample> samples;
  bool read(Reader& in);
  pdrnav_samples view() const;
};

}  // namespace wire

template <class Plugin>
class IsolatedPluginProcess::HandlerFor : public IsolatedPluginProcess::Handler {
 public:
  explicit HandlerFor(std::unique_ptr<Plugin> plugin) : plugin_(std::move(plugin)) {}
  const std::string& type() const override { return plugin_->type(); }

 protected:
  std::unique_ptr<Plugin> plugin_;
  wire::Stride stride_;  // the request's stride (its buffer reused)
};

// What the adapters have in common: an Interface (HeadingAid, ContextClassifier) whose Plugin
// instance (PluginHeadingAid, PluginContextClassifier) lives in an IsolatedPluginProcess. The
// Adapter (CRTP) inherits the constructor and says what it is (static constexpr Kind kKind)
// and how its child serves the instance (static child_side(std::unique_ptr<Plugin>): its
// IsolatedPluginProcess::HandlerFor<Plugin>).
template <class Adapter, class Interface, class Plugin>
class IsolatedPlugin : public Interface {
 public:
  // Runs in the child only: opens the library and creates the instance (throwing what the
  // in-process path throws). `log` is the child's sink, which forwards to the host.
  using Factory = std::function<std::unique_ptr<Plugin>(PluginLogSink log)>;
  static constexpr std::chrono::milliseconds kDefaultTimeout = IsolatedPluginProcess::kDefaultTimeout;

  // Forks (see IsolatedPluginProcess: the caller must be single-threaded); the child makes the
  // instance with `make` and serves it.
  IsolatedPlugin(std::string instance_name, const Factory& make, PluginLogSink log,
                 std::chrono::milliseconds timeout = kDefaultTimeout)
      : process_(
            std::move(instance_name), Adapter::kKind,
            [&make](PluginLogSink sink) { return Adapter::child_side(make(std::move(sink))); }, std::move(log),
            timeout) {}

  const std::string& instance_name() const override { return process_.instance_name(); }
  const std::string& type() const override { return process_.type(); }
  std::string disabled_reason() const override { return process_.disabled_reason(); }
  // The child's pid while it runs, -1 once it has been reaped.
  pid_t child_pid() const { return process_.child_pid(); }

 protected:
  // Starts request_ with the stride: the footfall and the samples as the ABI has them.
  void start_request(const pdrnav_footfall& footfall, std::span<const NavigatedSample> samples) {
    to_abi_samples(samples, samples_);
    request_.clear();
    wire::append_stride(request_, footfall, samples_);
  }
  // Sends request_; the reply, one Raw ABI struct, is checked in the host by `validate` (whose
  // PluginError comes back naming the instance). Once the instance is disabled: disabled<Result>().
  template <class Raw, class Result>
  Result exchange(std::uint32_t type, const std::string& where, Result (*validate)(const Raw&, const std::string&)) {
    Raw out;
    if (!process_.call(type, request_.data(), request_.size(), where) || !process_.reply_as(out, where))
      return disabled<Result>();
    try {
      return validate(out, where);
    } catch (const PluginError& e) {
      process_.fail(e.message());
    }
  }
  // What a disabled instance says (a HeadingOutput, a ContextProposal): nothing, with the
  // status "disabled: why".
  template <class Result>
  Result disabled() const {
    Result r;
    r.status = "disabled: " + process_.disabled_reason();
    return r;
  }

  IsolatedPluginProcess process_;
  std::vector<std::byte> request_;  // reused: no allocation per footfall once grown

 private:
  std::vector<pdrnav_imu_sample> samples_;
};

}  // namespace pdrnav
