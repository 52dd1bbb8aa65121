#pragma once
// The host-services table (pdrnav_host_services) of one plugin instance: logging into a
// PluginLogSink, typed reads of the instance's params section (a ConfigNode, so wrong types
// keep their FILE:LINE key.path message), the data time of the current footfall and the
// instance's reported status. Every trampoline is noexcept: nothing thrown here may cross
// into the plugin's C frames.
//
// Not copyable or movable: the table points back at this object.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>

#include "pdrnav/aiding/plugin_log_sink.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/geo/site_field.hpp"
#include "pdrnav/sdk/plugin_abi.h"

namespace pdrnav {

class PluginHostServices {
 public:
  // params: the instance's params mapping, or nullopt when the config has none.
  PluginHostServices(std::string instance, std::optional<ConfigNode> params, PluginLogSink log);
  PluginHostServices(const PluginHostServices&) = delete;
  PluginHostServices& operator=(const PluginHostServices&) = delete;

  const pdrnav_host_services* table() const { return &table_; }
  const std::string& instance() const { return instance_; }

  void set_data_time(double t) { data_time_ = t; }
  // What the instances before this one said at the current footfall, for the aid_output
  // service (ABI 1.5); must stay valid until replaced (an empty span outside on_footfall).
  void set_earlier_reports(std::span<const pdrnav_aid_report> reports) { earlier_ = reports; }
  // The site's reference field for the site_field service (ABI 1.1); set before create().
  void set_site_field(const geo::SiteField& field);
  // A walker's name: the path service gives "_file" parameters that walker's own file
  // (tagged_file_path in heading_aid_loader.hpp); "" = as written.
  void set_file_tag(std::string tag) { file_tag_ = std::move(tag); }

  // The last message the plugin logged at error level (the host quotes it when a call fails).
  const std::string& last_error() const { return last_error_; }
  void clear_last_error() { last_error_.clear(); }
  // The first config read of a wrong type: "FILE:LINE: key.path: expected a number, got 'x'".
  const std::string& config_problem() const { return config_problem_; }

  // What the plugin last passed to report_status.
  const std::string& status() const { return status_; }
  std::uint32_t status_flags() const { return status_flags_; }

  // Throws ConfigError for the first params key (also in nested maps) the plugin never read.
  void reject_unknown_params() const;

 private:
  // The mapping holding the last part of a dotted key, or nullopt; sets *wrong_type when a
  // part is not a mapping.
  const ConfigNode* section_for(const std::string& dotted, std::string& last, bool& wrong_type);
  void record_config_problem(const std::string& what);

  static void log_cb(void* ctx, std::int32_t level, const char* message) noexcept;
  // The common path of the typed config callbacks: resolve the dotted key, then `read`.
  template <typename Read>
  static std::int32_t config_value(void* ctx, const char* key, Read read) noexcept;
  static std::int32_t number_cb(void* ctx, const char* key, double* value) noexcept;
  static std::int32_t text_cb(void* ctx, const char* key, const char** value) noexcept;
  static std::int32_t boolean_cb(void* ctx, const char* key, std::int32_t* value) noexcept;
  static double data_time_cb(void* ctx) noexcept;
  static void status_cb(void* ctx, std::uint32_t flags, const char* status) noexcept;
  static std::int32_t site_field_cb(void* ctx, pdrnav_site_field* out) noexcept;
  static std::int32_t path_cb(void* ctx, const char* key, const char** value) noexcept;
  static std::int32_t aid_output_cb(void* ctx, const char* instance, pdrnav_heading_output* out) noexcept;

  std::string instance_;
  std::optional<ConfigNode> params_;
  std::map<std::string, ConfigNode> sections_;  // nested maps, by dotted path: one read-set each
  PluginLogSink log_;
  pdrnav_host_services table_{};
  double data_time_;
  std::string last_error_;
  std::string config_problem_;
  std::string status_;
  std::uint32_t status_flags_ = 0;
  std::optional<pdrnav_site_field> site_;
  std::span<const pdrnav_aid_report> earlier_;
  std::deque<std::string> texts_;  // config_text results: stable addresses until destruction
  std::string file_tag_;
};

}  // namespace pdrnav
