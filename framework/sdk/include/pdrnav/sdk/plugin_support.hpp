#pragma once
// What every C++ plugin uses, whatever its kind (heading aid: heading_aid_plugin.hpp; context
// classifier: context_classifier_plugin.hpp): the host services with C++ types, the footfall's
// samples as a range, and the boundary helpers that keep exceptions on the plugin's side.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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

// A named value of an instance's output; nullopt when absent or NaN ("not available").
inline std::optional<double> named_value(const pdrnav_heading_output& o, std::string_view name) {
  const std::uint32_t n = o.value_count < PDRNAV_MAX_VALUES ? o.value_count : PDRNAV_MAX_VALUES;
  for (std::uint32_t i = 0; i < n; ++i)
    if (name == o.values[i].name) return std::isnan(o.values[i].value) ? std::nullopt : std::optional(o.values[i].value);
  return std::nullopt;
}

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
  // What the heading-aid instance `instance` said at this footfall (ABI 1.5). Only instances
  // configured before this one have spoken; call it from on_footfall. nullopt when it has not
  // spoken, or the host is older than 1.5.
  std::optional<pdrnav_heading_output> aid_output(const char* instance) const {
    if (!pdrnav_has_field(s_, pdrnav_host_services, aid_output) || !s_->aid_output) return std::nullopt;
    pdrnav_heading_output o{};
    o.struct_size = sizeof o;
    if (s_->aid_output(s_->host_context, instance, &o) != PDRNAV_CONFIG_FOUND) return std::nullopt;
    return o;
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

namespace detail {

inline void copy_text(char* out, std::size_t size, const std::string& s) {
  const std::size_t n = s.size() < size - 1 ? s.size() : size - 1;
  std::memcpy(out, s.data(), n);
  out[n] = '\0';
}

// Named values into the ABI's fixed array; returns how many fit (the rest are dropped).
inline std::uint32_t copy_values(const std::vector<std::pair<std::string, double>>& values,
                                 pdrnav_named_value (&out)[PDRNAV_MAX_VALUES]) {
  std::uint32_t n = 0;
  for (const auto& [name, value] : values) {
    if (n == PDRNAV_MAX_VALUES) break;
    copy_text(out[n].name, sizeof out[n].name, name);
    out[n].value = value;
    ++n;
  }
  return n;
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

// create, destroy and the exception guard of every plugin call, for a plugin class derived
// from Base (which has host()). An instance handle is the Base pointer.
template <class Base, class Plugin>
struct InstanceCalls {
  static Base* self(pdrnav_instance* instance) { return reinterpret_cast<Base*>(instance); }
  static pdrnav_instance* create(const pdrnav_host_services* services) noexcept {
    if (!services) return nullptr;
    const Host host(services);
    try {
      Base* p = new Plugin(host);
      return reinterpret_cast<pdrnav_instance*>(p);
    } catch (...) {
      log_exception(host, "create");
      return nullptr;
    }
  }
  static void destroy(pdrnav_instance* instance) noexcept {
    Base* p = self(instance);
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
};

}  // namespace detail
}  // namespace pdrnav::sdk
