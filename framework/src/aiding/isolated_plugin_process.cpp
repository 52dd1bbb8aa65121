#include "pdrnav/aiding/isolated_plugin_process.hpp"

#include <dirent.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "pdrnav/aiding/plugin_abi_conversion.hpp"
#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/common/error.hpp"

namespace pdrnav {

namespace {

// Message types beyond the adapters' requests. Host -> child: the adapter's requests (the
// host closing the channel means "destroy and exit"). Child -> host: log lines, then one
// terminal frame per request.
enum : std::uint32_t {
  kLog = IsolatedPluginProcess::kFirstReservedType,  // int32 level, message bytes
  kOk,           // create: the plugin's type; a request: the handler's reply
  kPluginError,  // u32 size + instance, message bytes
  kConfigError,  // message bytes
  kOtherError,   // message bytes (std::exception in the child)
};

constexpr int kChildFd = 3;  // the child's end of the channel, moved here in the child

using wire::append;

std::string text_of(const std::vector<std::byte>& b, std::size_t from = 0) {
  if (from >= b.size()) return {};
  return std::string(reinterpret_cast<const char*>(b.data()) + from, b.size() - from);
}

// --- the child -------------------------------------------------------------------------

void close_inherited_fds() {
  // Everything but stdin, stdout, stderr and the channel: the host's other channels (whose
  // EOF must reach their own children), its input file, any output it may have opened.
  if (::close_range(kChildFd + 1, ~0u, 0) == 0) return;
  std::vector<int> fds;
  if (DIR* d = ::opendir("/proc/self/fd")) {
    while (const dirent* e = ::readdir(d)) {
      const int fd = std::atoi(e->d_name);
      if (fd > kChildFd && fd != ::dirfd(d)) fds.push_back(fd);
    }
    ::closedir(d);
  }
  for (int fd : fds) ::close(fd);
}

void child_send(PluginChannel& ch, std::uint32_t type, const void* data, std::size_t size) {
  // The host gone: nothing left to serve (and never return into the host's code).
  if (ch.send(type, data, size, std::nullopt) != PluginChannel::Result::ok) ::_exit(0);
}

void child_send_text(PluginChannel& ch, std::uint32_t type, const std::string& s) {
  child_send(ch, type, s.data(), s.size());
}

void child_send_plugin_error(PluginChannel& ch, const PluginError& e) {
  std::vector<std::byte> b;
  const std::uint32_t n = static_cast<std::uint32_t>(e.instance().size());
  append(b, n);
  append(b, e.instance().data(), e.instance().size());
  append(b, e.message().data(), e.message().size());
  child_send(ch, kPluginError, b.data(), b.size());
}

// Serves one instance until the host closes the channel, then destroys it and exits. Never
// returns: the child must not run the host's code after fork (its stack holds the host's
// pipeline) nor flush the host's stdio buffers at exit (_exit, not exit).
[[noreturn]] void serve(const IsolatedPluginProcess::Factory& make) noexcept {
  try {
    PluginChannel ch(kChildFd);
    PluginLogSink sink = [&ch](PluginLogLevel level, const std::string&, const std::string& message) {
      std::vector<std::byte> b;
      append(b, static_cast<std::int32_t>(level));
      append(b, message.data(), message.size());
      child_send(ch, kLog, b.data(), b.size());
    };
    std::unique_ptr<IsolatedPluginProcess::Handler> handler;
    try {
      handler = make(sink);
    } catch (const PluginError& e) {
      child_send_plugin_error(ch, e);
      ::_exit(0);
    } catch (const ConfigError& e) {
      child_send_text(ch, kConfigError, e.what());
      ::_exit(0);
    } catch (const std::exception& e) {
      child_send_text(ch, kOtherError, e.what());
      ::_exit(0);
    }
    child_send_text(ch, kOk, handler->type());

    std::uint32_t type = 0;
    std::vector<std::byte> req;
    std::vector<std::byte> reply;
    while (ch.receive(type, req, std::nullopt) == PluginChannel::Result::ok) {
      try {
        reply.clear();
        if (type < IsolatedPluginProcess::kFirstReservedType && handler->serve(type, req, reply)) {
          child_send(ch, kOk, reply.data(), reply.size());
        } else {
          child_send_text(ch, kOtherError, "malformed request " + std::to_string(type));
        }
      } catch (const PluginError& e) {
        child_send_plugin_error(ch, e);
      } catch (const std::exception& e) {
        child_send_text(ch, kOtherError, e.what());
      }
      std::fflush(stdout);  // the plugin's printf, in call order (stdout is stderr here)
    }
    handler.reset();
    std::fflush(stdout);
    std::fflush(stderr);
  } catch (...) {
    ::_exit(1);
  }
  ::_exit(0);
}

}  // namespace

// --- the host --------------------------------------------------------------------------

IsolatedPluginProcess::IsolatedPluginProcess(std::string instance_name, Kind kind, const Factory& make,
                                             PluginLogSink log, std::chrono::milliseconds timeout)
    : name_(std::move(instance_name)), type_(name_), kind_(kind), log_(std::move(log)), timeout_(timeout) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    throw PluginError(name_, std::string("cannot isolate the instance: socketpair: ") + std::strerror(errno), "",
                      kind_.role);
  // The child gets copies of our stdio buffers: empty them first, or a plugin's exit() (which
  // flushes them) would write our pending output a second time.
  std::fflush(nullptr);
  const pid_t host = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw PluginError(name_, std::string("cannot isolate the instance: fork: ") + std::strerror(err), "", kind_.role);
  }
  if (pid == 0) {
    // The child dies with the host (a killed host leaves no plugin running).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != host) ::_exit(0);
    // A fault in the plugin kills the child with its own signal, so the host can name it; a
    // handler inherited from the host (a sanitizer's) would turn it into a plain exit.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
    // Plugin printf goes to stderr: it can never land in a track written to stdout.
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    if (fds[1] != kChildFd) {
      ::dup2(fds[1], kChildFd);  // clears close-on-exec, harmless: nothing execs
    }
    close_inherited_fds();
    serve(make);
  }
  ::close(fds[1]);
  pid_ = pid;
  channel_ = PluginChannel(fds[0]);
  if (!await_reply(PluginChannel::Clock::now() + timeout_, "in create"))
    throw PluginError(name_, "create failed: the plugin's process " + disabled_, "", kind_.role);
  type_ = text_of(reply_);
  creating_ = false;
}

IsolatedPluginProcess::~IsolatedPluginProcess() {
  if (pid_ < 0) return;
  channel_.close();  // the child destroys the instance and exits
  const auto until = PluginChannel::Clock::now() + timeout_;
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0) {
    if (PluginChannel::Clock::now() >= until) {
      ::kill(pid_, SIGKILL);  // a destroy that hangs
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::string IsolatedPluginProcess::reap(bool kill_first) {
  if (pid_ < 0) return "ended";
  bool killed = false;
  if (kill_first) killed = ::kill(pid_, SIGKILL) == 0;
  int status = 0;
  pid_t r = 0;
  // After an EOF the child is normally exiting already; one that closed its end and goes on
  // gets a short grace, then SIGKILL.
  const auto until = PluginChannel::Clock::now() + std::chrono::milliseconds(200);
  while ((r = ::waitpid(pid_, &status, killed ? 0 : WNOHANG)) == 0 || (r < 0 && errno == EINTR)) {
    if (!killed && PluginChannel::Clock::now() >= until) {
      killed = ::kill(pid_, SIGKILL) == 0;
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  pid_ = -1;
  if (r < 0) return "ended (exit status unknown)";
  if (WIFSIGNALED(status)) {
    if (killed && WTERMSIG(status) == SIGKILL) return "closed its channel (killed)";
    const char* name = ::strsignal(WTERMSIG(status));
    return std::string("crashed (") + (name ? name : "signal " + std::to_string(WTERMSIG(status))) + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended";
}

void IsolatedPluginProcess::disable(const std::string& what, const std::string& when) {
  channel_.close();
  disabled_ = what + " " + when;
  if (creating_) return;  // the constructor throws instead
  if (log_) {
    try {
      log_(PluginLogLevel::warning, name_, "disabled: " + disabled_ + "; " + kind_.consequence);
    } catch (...) {
    }
  } else {
    std::fprintf(stderr, "pdrnav: warning: %s: disabled: %s; %s\n", name_.c_str(), disabled_.c_str(),
                 kind_.consequence);
  }
}

void IsolatedPluginProcess::forward_log(const std::vector<std::byte>& payload) const {
  std::int32_t level = 0;
  if (payload.size() >= sizeof level) std::memcpy(&level, payload.data(), sizeof level);
  const auto lv = static_cast<PluginLogLevel>(level < PDRNAV_LOG_TRACE   ? PDRNAV_LOG_TRACE
                                              : level > PDRNAV_LOG_ERROR ? PDRNAV_LOG_ERROR
                                                                         : level);
  const std::string message = text_of(payload, sizeof level);
  if (log_) {
    try {
      log_(lv, name_, message);
    } catch (...) {
    }
  } else if (lv >= PluginLogLevel::warning) {
    std::fprintf(stderr, "pdrnav: %s: %s: %s\n", to_string(lv), name_.c_str(), message.c_str());
  }
}

void IsolatedPluginProcess::throw_child_error(std::uint32_t type) const {
  if (type == kConfigError) throw ConfigError(text_of(reply_));
  if (type == kPluginError) {
    std::uint32_t n = 0;
    if (reply_.size() >= sizeof n) std::memcpy(&n, reply_.data(), sizeof n);
    if (reply_.size() >= sizeof n + n) {
      const std::string whole = text_of(reply_, sizeof n);
      throw PluginError(whole.substr(0, n), whole.substr(n), "", kind_.role);
    }
  }
  fail(text_of(reply_));
}

void IsolatedPluginProcess::fail(const std::string& what) const {
  throw PluginError(name_, "(" + type_ + ") " + what, "", kind_.role);
}

bool IsolatedPluginProcess::await_reply(PluginChannel::Deadline deadline, const std::string& when) {
  for (;;) {
    std::uint32_t type = 0;
    const PluginChannel::Result r = channel_.receive(type, reply_, deadline);
    if (r != PluginChannel::Result::ok) {
      lose_child(r, "hung (no answer within " + std::to_string(timeout_.count()) + " ms; killed)", when);
      return false;
    }
    if (type == kLog) {
      forward_log(reply_);
      continue;
    }
    if (type == kOk) return true;
    if (type == kPluginError || type == kConfigError || type == kOtherError) {
      if (creating_) reap(false);  // the child exits after a failed create
      throw_child_error(type);
    }
    disable("sent a malformed reply (type " + std::to_string(type) + "; killed)", when);
    reap(true);
    return false;
  }
}

bool IsolatedPluginProcess::call(std::uint32_t type, const void* data, std::size_t size, const std::string& when) {
  if (disabled()) return false;
  const auto deadline = PluginChannel::Clock::now() + timeout_;
  const PluginChannel::Result r = channel_.send(type, data, size, deadline);
  if (r != PluginChannel::Result::ok) {
    lose_child(r, "hung (not reading its requests within " + std::to_string(timeout_.count()) + " ms; killed)", when);
    return false;
  }
  return await_reply(deadline, when);
}

bool IsolatedPluginProcess::reply_of_size(std::size_t size, const std::string& when) {
  if (reply_.size() == size) return true;
  disable("sent a malformed reply (" + std::to_string(reply_.size()) + " bytes; killed)", when);
  reap(true);
  return false;
}

void IsolatedPluginProcess::lose_child(PluginChannel::Result r, const std::string& hung, const std::string& when) {
  if (r == PluginChannel::Result::timeout) {
    disable(hung, when);
    reap(true);
  } else {
    channel_.close();
    disable(reap(false), when);
  }
}

// --- the request encoding -----------------------------------------------------------------

namespace wire {

void append_text(std::vector<std::byte>& b, std::string_view s) {
  append(b, static_cast<std::uint32_t>(s.size()));
  append(b, s.data(), s.size());
  b.push_back(std::byte{0});
}

void append_stride(std::vector<std::byte>& b, const pdrnav_footfall& footfall,
                   const std::vector<pdrnav_imu_sample>& samples) {
  append(b, footfall);
  append(b, static_cast<std::uint64_t>(samples.size()));
  append(b, samples.data(), samples.size() * sizeof(pdrnav_imu_sample));
}

const char* Reader::text() {
  std::uint32_t n = 0;
  if (!read(n) || remaining() <= n || bytes_[at_ + n] != std::byte{0}) return nullptr;
  const char* s = reinterpret_cast<const char*>(bytes_.data() + at_);
  at_ += std::size_t{n} + 1;
  return s;
}

bool Stride::read(Reader& in) {
  std::uint64_t n = 0;
  if (!in.read(footfall) || !in.read(n) || n > in.remaining() / sizeof(pdrnav_imu_sample)) return false;
  samples.resize(n);
  for (auto& s : samples) in.read(s);
  return true;
}

pdrnav_samples Stride::view() const { return abi_samples_view(samples); }

void append_aid_reports(std::vector<std::byte>& b, std::span<const AidReport> reports) {
  append(b, static_cast<std::uint32_t>(reports.size()));
  for (const AidReport& r : reports) {
    append(b, std::int32_t{r.active ? 1 : 0});
    append_text(b, *r.instance);
    append_text(b, *r.type);
    append(b, to_abi_output(*r.output));
  }
}

bool read_aid_reports(Reader& in, AbiAidReports& out) {
  std::uint32_t n = 0;
  // Every report takes at least this much of the request.
  constexpr std::size_t kLeast = sizeof(std::int32_t) + 2 * (sizeof(std::uint32_t) + 1) + sizeof(pdrnav_heading_output);
  if (!in.read(n) || n > in.remaining() / kLeast) return false;
  out.outputs.resize(n);
  out.reports.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::int32_t active = 0;
    const char* instance = nullptr;
    const char* type = nullptr;
    if (!in.read(active) || !(instance = in.text()) || !(type = in.text()) || !in.read(out.outputs[i])) return false;
    out.reports[i] = abi_aid_report(active != 0, instance, type, &out.outputs[i]);
  }
  return true;
}

}  // namespace wire

}  // namespace pdrnav
