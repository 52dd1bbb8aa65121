#pragma once
// Header-only C++ convenience over plugin_abi.h: derive from HeadingAidPlugin, register with
// PDRNAV_REGISTER_HEADING_AID, and the macro writes the C entry point, the descriptor and the
// trampolines. Exceptions never cross the boundary: every trampoline catches them, logs
// what() through the host and returns an error (create returns NULL).
//
//   class Offset : public pdrnav::sdk::HeadingAidPlugin {
//    public:
//     explicit Offset(const pdrnav::sdk::Host& host)
//         : HeadingAidPlugin(host), offset_(host.number("offset_deg", 0.0) * M_PI / 180) {}
//     pdrnav::sdk::HeadingOutput on_footfall(const pdrnav_footfall&, pdrnav::sdk::SampleRange) override {
//       return pdrnav::sdk::HeadingOutput::correction(offset_, 1e-4);
//     }
//    private:
//     double offset_;
//   };
//   PDRNAV_REGISTER_HEADING_AID(Offset, "offset", "1.0.0", "MIT", "Fixed offset", "indoor")
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav::sdk {

enum class LogLevel : std::int32_t {
  trace = PDRNAV_LOG_TRACE,
  debug = PDRNAV_LOG_DEBUG,
  info = PDRNAV_LOG_INFO,
  warning = PDRNAV_LOG_WARNING,
  error = PDRNAV_LOG_ERROR,
};

// A config value of the wrong type, or a required one missing. Thrown from a constructor it
// makes create fail; the host then reports the FILE:LINE of the offending key.
class ConfigProblem : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The host services of one instance, with C++ types. Cheap to copy (one pointer).
class Host {
 public:
  explicit Host(const pdrnav_host_services* services) : s_(services) {}

  const pdrnav_host_services& raw() const { return *s_; }
  std::string instance_name() const { return s_->instance_name ? s_->instance_name : ""; }

  void log(LogLevel level, const std::string& message) const {
    s_->log(s_->host_context, static_cast<std::int32_t>(level), message.c_str());
  }
  void debug(const std::string& m) const { log(LogLevel::debug, m); }
  void info(const std::string& m) const { log(LogLevel::info, m); }
  void warn(const std::string& m) const { log(LogLevel::warning, m); }
  void error(const std::string& m) const { log(LogLevel::error, m); }

  // Config of this instance (its params section). Absent -> default; wrong type -> throws.
  double number(const char* key, double default_value) const {
    double v = default_value;
    check(s_->config_number(s_->host_context, key, &v), key, "a number");
    return v;
  }
  double required_number(const char* key) const {
    double v = 0.0;
    if (check(s_->config_number(s_->host_context, key, &v), key, "a number")) return v;
    throw ConfigProblem(std::string("params.") + key + ": required number is missing");
  }
  std::string text(const char* key, const std::string& default_value) const {
    return string_value(s_->config_text, key, default_value, "a text value");
  }
  // A path param resolved against its config file's directory (ABI 1.1; a 1.0 host gives the
  // text as written).
  std::string path(const char* key, const std::string& default_value) const {
    if (!pdrnav_has_field(s_, pdrnav_host_services, config_path) || !s_->config_path) return text(key, default_value);
    return string_value(s_->config_path, key, default_value, "a path");
  }
  bool boolean(const char* key, bool default_value) const {
    std::int32_t v = default_value ? 1 : 0;
    check(s_->config_boolean(s_->host_context, key, &v), key, "true or false");
    return v != 0;
  }

  // Data time of the footfall being processed (s); NaN before the first.
  double data_time() const { return s_->data_time(s_->host_context); }
  void report_status(std::uint32_t flags, const std::string& status) const {
    s_->report_status(s_->host_context, flags, status.c_str());
  }
  // The site's reference field (ABI 1.1); nullopt when no site is configured or the host is
  // older than 1.1.
  std::optional<pdrnav_site_field> site_field() const {
    if (!pdrnav_has_field(s_, pdrnav_host_services, site_field) || !s_->site_field) return std::nullopt;
    pdrnav_site_field f{};
    f.struct_size = sizeof f;
    if (s_->site_field(s_->host_context, &f) != PDRNAV_CONFIG_FOUND) return std::nullopt;
    return f;
  }

 private:
  using StringService = std::int32_t (*)(void*, const char*, const char**);
  std::string string_value(StringService service, const char* key, const std::string& default_value,
                           const char* expected) const {
    const char* v = nullptr;
    return check(service(s_->host_context, key, &v), key, expected) && v ? std::string(v) : default_value;
  }
  // True when found; throws on a wrong type.
  static bool check(std::int32_t result, const char* key, const char* expected) {
    if (result == PDRNAV_CONFIG_WRONG_TYPE) throw ConfigProblem(std::string("params.") + key + ": expected " + expected);
    return result == PDRNAV_CONFIG_FOUND;
  }
  const pdrnav_host_services* s_;
};

// Whether the host's fused heading is absolute (ABI 1.1). A 1.0 host does not say: its seed
// is taken at its word, as before.
inline bool fused_heading_absolute(const pdrnav_footfall& f) {
  return !pdrnav_has_field(&f, pdrnav_footfall, fused_heading_absolute) || f.fused_heading_absolute != 0;
}

// The heading increment of the walker's motion: the PDR increment without what the filter
// corrected while the walker stood (ABI 1.1; a 1.0 host's increment is taken whole).
inline double motion_heading_increment(const pdrnav_footfall& f) {
  return pdrnav_has_field(&f, pdrnav_footfall, rest_heading_correction_rad)
             ? f.heading_increment_rad - f.rest_heading_correction_rad
             : f.heading_increment_rad;
}

// The samples of a footfall as a range of pdrnav_imu_sample, honouring the host's stride.
class SampleRange {
 public:
  class iterator {
   public:
    iterator(const unsigned char* p, std::size_t stride) : p_(p), stride_(stride) {}
    const pdrnav_imu_sample& operator*() const { return *reinterpret_cast<const pdrnav_imu_sample*>(p_); }
    const pdrnav_imu_sample* operator->() const { return &**this; }
    iterator& operator++() {
      p_ += stride_;
      return *this;
    }
    bool operator==(const iterator& o) const { return p_ == o.p_; }
    bool operator!=(const iterator& o) const { return p_ != o.p_; }

   private:
    const unsigned char* p_;
    std::size_t stride_;
  };

  explicit SampleRange(const pdrnav_samples* s)
      : base_(s && s->data ? reinterpret_cast<const unsigned char*>(s->data) : nullptr),
        stride_(s ? s->sample_size : sizeof(pdrnav_imu_sample)),
        count_(s && s->data ? static_cast<std::size_t>(s->count) : 0) {}

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  // ABI 1.2: the host passes each sample's attitude and stance flag (an older host does not).
  bool navigated() const {
    return base_ != nullptr && stride_ >= offsetof(pdrnav_imu_sample, stance) + sizeof(int32_t);
  }
  const pdrnav_imu_sample& operator[](std::size_t i) const {
    return *reinterpret_cast<const pdrnav_imu_sample*>(base_ + i * stride_);
  }
  iterator begin() const { return iterator(base_, stride_); }
  iterator end() const { return iterator(base_ + count_ * stride_, stride_); }

 private:
  const unsigned char* base_;
  std::size_t stride_;
  std::size_t count_;
};

// What on_footfall returns; converted into pdrnav_heading_output at the boundary (status and
// names are truncated to the ABI's fixed sizes, values beyond PDRNAV_MAX_VALUES are dropped).
struct HeadingOutput {
  enum class Kind : std::int32_t {
    none = PDRNAV_OUTPUT_NONE,
    absolute_heading = PDRNAV_OUTPUT_ABSOLUTE_HEADING,
    heading_correction = PDRNAV_OUTPUT_HEADING_CORRECTION,
  };
  Kind kind = Kind::none;
  double heading_rad = 0.0;
  double variance_rad2 = 0.0;
  std::uint32_t flags = 0;
  std::string status;
  std::vector<std::pair<std::string, double>> values;

  static HeadingOutput none(std::uint32_t flags = 0, std::string status = {}) {
    HeadingOutput o;
    o.flags = flags;
    o.status = std::move(status);
    return o;
  }
  static HeadingOutput absolute(double heading_rad, double variance_rad2) {
    HeadingOutput o;
    o.kind = Kind::absolute_heading;
    o.heading_rad = heading_rad;
    o.variance_rad2 = variance_rad2;
    return o;
  }
  static HeadingOutput correction(double correction_rad, double variance_rad2) {
    HeadingOutput o;
    o.kind = Kind::heading_correction;
    o.heading_rad = correction_rad;
    o.variance_rad2 = variance_rad2;
    return o;
  }
  HeadingOutput& with(std::string name, double value) {
    values.emplace_back(std::move(name), value);
    return *this;
  }
};

// Base class of a C++ plugin. The derived class needs a constructor taking const Host&;
// read every parameter there (the host rejects params keys nobody read once create returns).
// All calls come on the pipeline thread, one at a time.
class HeadingAidPlugin {
 public:
  explicit HeadingAidPlugin(const Host& host) : host_(host) {}
  virtual ~HeadingAidPlugin() = default;
  HeadingAidPlugin(const HeadingAidPlugin&) = delete;
  HeadingAidPlugin& operator=(const HeadingAidPlugin&) = delete;

  // Handover at activation: the host's fused heading (compass, rad) and its variance (rad^2).
  virtual void seed(double /*fused_heading_rad*/, double /*variance_rad2*/) {}
  virtual void set_active(bool /*active*/) {}
  // Every footfall, active or not. footfall and samples are valid only during the call.
  virtual HeadingOutput on_footfall(const pdrnav_footfall& footfall, SampleRange samples) = 0;

  const Host& host() const { return host_; }

 private:
  Host host_;
};

namespace detail {

inline void copy_text(char* out, std::size_t size, const std::string& s) {
  const std::size_t n = s.size() < size - 1 ? s.size() : size - 1;
  std::memcpy(out, s.data(), n);
  out[n] = '\0';
}

inline void to_abi(const HeadingOutput& in, pdrnav_heading_output* out) {
  out->kind = static_cast<std::int32_t>(in.kind);
  out->heading_rad = in.heading_rad;
  out->variance_rad2 = in.variance_rad2;
  out->flags = in.flags;
  copy_text(out->status, sizeof out->status, in.status);
  std::uint32_t n = 0;
  for (const auto& [name, value] : in.values) {
    if (n == PDRNAV_MAX_VALUES) break;
    copy_text(out->values[n].name, sizeof out->values[n].name, name);
    out->values[n].value = value;
    ++n;
  }
  out->value_count = n;
}

inline void log_exception(const Host& host, const char* call) noexcept {
  try {
    throw;
  } catch (const std::exception& e) {
    try {
      host.error(std::string(call) + ": " + e.what());
    } catch (...) {
    }
  } catch (...) {
    try {
      host.error(std::string(call) + ": unknown exception");
    } catch (...) {
    }
  }
}

inline HeadingAidPlugin* self(pdrnav_instance* instance) { return reinterpret_cast<HeadingAidPlugin*>(instance); }

template <class Plugin>
struct Trampolines {
  static pdrnav_instance* create(const pdrnav_host_services* services) noexcept {
    if (!services) return nullptr;
    const Host host(services);
    try {
      HeadingAidPlugin* p = new Plugin(host);
      return reinterpret_cast<pdrnav_instance*>(p);
    } catch (...) {
      log_exception(host, "create");
      return nullptr;
    }
  }
  static void destroy(pdrnav_instance* instance) noexcept {
    HeadingAidPlugin* p = self(instance);
    if (!p) return;
    const Host host = p->host();
    try {
      delete p;
    } catch (...) {
      log_exception(host, "destroy");
    }
  }
  // Runs `body` on the instance; an exception is logged as "call: what" and becomes an error.
  template <class Body>
  static std::int32_t guarded(pdrnav_instance* instance, const char* call, Body&& body) noexcept {
    try {
      body(*self(instance));
      return PDRNAV_OK;
    } catch (...) {
      log_exception(self(instance)->host(), call);
      return PDRNAV_ERROR;
    }
  }
  static std::int32_t seed(pdrnav_instance* instance, double heading, double variance) noexcept {
    return guarded(instance, "seed", [&](HeadingAidPlugin& p) { p.seed(heading, variance); });
  }
  static std::int32_t set_active(pdrnav_instance* instance, std::int32_t active) noexcept {
    return guarded(instance, "set_active", [&](HeadingAidPlugin& p) { p.set_active(active != 0); });
  }
  static std::int32_t on_footfall(pdrnav_instance* instance, const pdrnav_footfall* footfall,
                                  const pdrnav_samples* samples, pdrnav_heading_output* output) noexcept {
    return guarded(instance, "on_footfall",
                   [&](HeadingAidPlugin& p) { to_abi(p.on_footfall(*footfall, SampleRange(samples)), output); });
  }
};

template <class Plugin>
constexpr pdrnav_plugin_descriptor make_descriptor(const char* name, const char* version, const char* license,
                                                   const char* description, const char* const* contexts) {
  pdrnav_plugin_descriptor d{};
  d.struct_size = sizeof(pdrnav_plugin_descriptor);
  d.abi_major = PDRNAV_ABI_MAJOR;
  d.abi_minor = PDRNAV_ABI_MINOR;
  d.name = name;
  d.version = version;
  d.license = license;
  d.description = description;
  d.contexts = contexts;
  d.create = &Trampolines<Plugin>::create;
  d.destroy = &Trampolines<Plugin>::destroy;
  d.seed = &Trampolines<Plugin>::seed;
  d.set_active = &Trampolines<Plugin>::set_active;
  d.on_footfall = &Trampolines<Plugin>::on_footfall;
  return d;
}

}  // namespace detail
}  // namespace pdrnav::sdk

// Defines the library's entry point. Use once per library, at namespace scope. The trailing
// arguments are the contexts the plugin is meant for (string literals; none: any context).
#define PDRNAV_REGISTER_HEADING_AID(Class, name, version, license, description, ...)                    \
  namespace {                                                                                         \
  const char* const pdrnav_registered_contexts_[] = {__VA_ARGS__ __VA_OPT__(, ) nullptr};             \
  }                                                                                                   \
  static_assert(std::is_base_of_v<::pdrnav::sdk::HeadingAidPlugin, Class>,                            \
                #Class " must derive from pdrnav::sdk::HeadingAidPlugin");                           \
  extern "C" PDRNAV_PLUGIN_EXPORT const pdrnav_plugin_descriptor* pdrnav_plugin_entry(void) {         \
    static const pdrnav_plugin_descriptor descriptor = ::pdrnav::sdk::detail::make_descriptor<Class>( \
        name, version, license, description, pdrnav_registered_contexts_);                            \
    return &descriptor;                                                                               \
  }
