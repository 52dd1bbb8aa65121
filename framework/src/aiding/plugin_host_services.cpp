#include "pdrnav/aiding/plugin_host_services.hpp"

#include "pdrnav/aiding/heading_aid_loader.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include "pdrnav/common/error.hpp"

namespace pdrnav {

PluginHostServices::PluginHostServices(std::string instance, std::optional<ConfigNode> params, PluginLogSink log)
    : instance_(std::move(instance)),
      params_(std::move(params)),
      log_(std::move(log)),
      data_time_(std::numeric_limits<double>::quiet_NaN()) {
  table_.struct_size = sizeof(pdrnav_host_services);
  table_.abi_major = PDRNAV_ABI_MAJOR;
  table_.abi_minor = PDRNAV_ABI_MINOR;
  table_.host_context = this;
  table_.instance_name = instance_.c_str();
  table_.log = &log_cb;
  table_.config_number = &number_cb;
  table_.config_text = &text_cb;
  table_.config_boolean = &boolean_cb;
  table_.data_time = &data_time_cb;
  table_.report_status = &status_cb;
  table_.site_field = &site_field_cb;
  table_.config_path = &path_cb;
  table_.aid_output = &aid_output_cb;
}

void PluginHostServices::set_site_field(const geo::SiteField& f) {
  pdrnav_site_field o{};
  o.struct_size = sizeof o;
  o.latitude_deg = f.site.latitude_deg;
  o.longitude_deg = f.site.longitude_deg;
  o.altitude_m = f.site.altitude_m;
  o.decimal_year = f.decimal_year;
  o.declination_rad = f.declination_rad;
  o.inclination_rad = f.inclination_rad;
  o.total_uT = f.total_uT;
  o.horizontal_uT = f.horizontal_uT;
  for (int i = 0; i < 3; ++i) o.field_enu_uT[i] = f.enu_uT[i];
  site_ = o;
}

const ConfigNode* PluginHostServices::section_for(const std::string& dotted, std::string& last, bool& wrong_type) {
  wrong_type = false;
  if (!params_) return nullptr;
  const ConfigNode* node = &*params_;
  std::size_t start = 0;
  for (std::size_t dot; (dot = dotted.find('.', start)) != std::string::npos; start = dot + 1) {
    const std::string prefix = dotted.substr(0, dot);
    auto it = sections_.find(prefix);
    if (it == sections_.end()) {
      auto child = node->find_child(dotted.substr(start, dot - start));
      if (!child) return nullptr;
      if (!child->is_map()) {
        wrong_type = true;
        record_config_problem(child->where() + ": " + child->path() + ": expected a mapping");
        return nullptr;
      }
      it = sections_.emplace(prefix, *child).first;
    }
    node = &it->second;
  }
  last = dotted.substr(start);
  return node;
}

void PluginHostServices::record_config_problem(const std::string& what) {
  if (config_problem_.empty()) config_problem_ = what;
}

void PluginHostServices::reject_unknown_params() const {
  if (!params_) return;
  params_->reject_unknown_keys();
  for (const auto& [path, node] : sections_) node.reject_unknown_keys();
}

namespace {
PluginHostServices& self(void* ctx) { return *static_cast<PluginHostServices*>(ctx); }
}  // namespace

void PluginHostServices::log_cb(void* ctx, std::int32_t level, const char* message) noexcept {
  try {
    auto& s = self(ctx);
    const std::string m = message ? message : "";
    const auto lv = static_cast<PluginLogLevel>(level < PDRNAV_LOG_TRACE   ? PDRNAV_LOG_TRACE
                                                : level > PDRNAV_LOG_ERROR ? PDRNAV_LOG_ERROR
                                                                           : level);
    if (lv == PluginLogLevel::error) s.last_error_ = m;
    if (s.log_) {
      s.log_(lv, s.instance_, m);
    } else if (lv >= PluginLogLevel::warning) {
      std::fprintf(stderr, "pdrnav: %s: %s: %s\n", to_string(lv), s.instance_.c_str(), m.c_str());
    }
  } catch (...) {
    // A failing sink must not take the plugin down with it.
  }
}

template <typename Read>
std::int32_t PluginHostServices::config_value(void* ctx, const char* key, Read read) noexcept {
  try {
    auto& s = self(ctx);
    std::string last;
    bool wrong = false;
    const ConfigNode* node = key ? s.section_for(key, last, wrong) : nullptr;
    if (wrong) return PDRNAV_CONFIG_WRONG_TYPE;
    if (!node || !node->has(last)) return PDRNAV_CONFIG_ABSENT;
    try {
      read(s, *node, last);
      return PDRNAV_CONFIG_FOUND;
    } catch (const ConfigError& e) {
      s.record_config_problem(e.what());
      return PDRNAV_CONFIG_WRONG_TYPE;
    }
  } catch (...) {
    return PDRNAV_CONFIG_ABSENT;
  }
}

std::int32_t PluginHostServices::number_cb(void* ctx, const char* key, double* value) noexcept {
  return config_value(ctx, key, [value](PluginHostServices&, const ConfigNode& node, const std::string& k) {
    const double v = node.number(k, 0.0);
    if (value) *value = v;
  });
}

std::int32_t PluginHostServices::text_cb(void* ctx, const char* key, const char** value) noexcept {
  return config_value(ctx, key, [value](PluginHostServices& s, const ConfigNode& node, const std::string& k) {
    // Kept alive until destroy(): the ABI promises returned strings outlive the call.
    s.texts_.push_back(node.text(k, ""));
    if (value) *value = s.texts_.back().c_str();
  });
}

std::int32_t PluginHostServices::path_cb(void* ctx, const char* key, const char** value) noexcept {
  return config_value(ctx, key, [value](PluginHostServices& s, const ConfigNode& node, const std::string& k) {
    std::filesystem::path p(node.text(k, ""));
    if (!p.empty() && p.is_relative() && !node.file().empty())
      p = std::filesystem::path(node.file()).parent_path() / p;
    const bool file = k.size() >= 5 && k.compare(k.size() - 5, 5, "_file") == 0;
    s.texts_.push_back(file ? tagged_file_path(p.lexically_normal().string(), s.file_tag_) : p.lexically_normal().string());
    if (value) *value = s.texts_.back().c_str();
  });
}

std::int32_t PluginHostServices::boolean_cb(void* ctx, const char* key, std::int32_t* value) noexcept {
  return config_value(ctx, key, [value](PluginHostServices&, const ConfigNode& node, const std::string& k) {
    const bool v = node.boolean(k, false);
    if (value) *value = v ? 1 : 0;
  });
}

double PluginHostServices::data_time_cb(void* ctx) noexcept { return self(ctx).data_time_; }

void PluginHostServices::status_cb(void* ctx, std::uint32_t flags, const char* status) noexcept {
  try {
    auto& s = self(ctx);
    s.status_ = status ? status : "";
    s.status_flags_ = flags;
  } catch (...) {
  }
}

namespace {
// The plugin may know a shorter (older) struct: fill only what it declared, keep its size.
template <class Struct>
std::int32_t copy_declared(const Struct& from, Struct* out) {
  const std::uint32_t size = out->struct_size;
  std::memcpy(out, &from, std::min<std::size_t>(size, sizeof(Struct)));
  out->struct_size = size;
  return PDRNAV_CONFIG_FOUND;
}
}  // namespace

std::int32_t PluginHostServices::site_field_cb(void* ctx, pdrnav_site_field* out) noexcept {
  const auto& s = self(ctx);
  if (!s.site_ || !out) return PDRNAV_CONFIG_ABSENT;
  return copy_declared(*s.site_, out);
}

std::int32_t PluginHostServices::aid_output_cb(void* ctx, const char* instance, pdrnav_heading_output* out) noexcept {
  const auto& s = self(ctx);
  if (!instance || !out) return PDRNAV_CONFIG_ABSENT;
  for (const pdrnav_aid_report& r : s.earlier_)
    if (r.instance_name && r.output && std::strcmp(r.instance_name, instance) == 0) return copy_declared(*r.output, out);
  return PDRNAV_CONFIG_ABSENT;
}

}  // namespace pdrnav
