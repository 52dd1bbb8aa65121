#include "pdrnav/aiding/plugin_abi_conversion.hpp"

#include <sstream>

#include "pdrnav/sdk/plugin_support.hpp"

namespace pdrnav {

namespace {
void copy3(double* out, const Eigen::Vector3d& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

void copy_wxyz(double* out, const Eigen::Quaterniond& q) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}
}  // namespace

pdrnav_footfall to_abi_footfall(const Footfall& f, double fused_heading, double fused_variance, bool fused_absolute) {
  pdrnav_footfall o{};
  o.struct_size = sizeof o;
  o.stance_samples = f.stance_samples;
  o.index = f.index;
  o.t = f.t;
  o.stance_start_t = f.stance_start_t;
  copy3(o.position, f.position);
  copy3(o.velocity, f.velocity);
  copy_wxyz(o.attitude_wxyz, f.attitude);
  copy3(o.step, f.step);
  o.heading_rad = f.heading_rad;
  o.heading_increment_rad = f.heading_increment_rad;
  o.dt_since_last = f.dt_since_last;
  o.turn_rate_rad_s = f.turn_rate_rad_s;
  o.gyro_z_rad_s = f.gyro_z_rad_s;
  o.accel_roll_rad = f.accel_roll_rad;
  o.accel_pitch_rad = f.accel_pitch_rad;
  copy3(o.mean_specific_force, f.mean_specific_force);
  copy3(o.mean_mag, f.mean_mag);
  o.has_mag = f.has_mag ? 1 : 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.position_covariance[3 * r + c] = f.position_covariance(r, c);
  o.heading_variance = f.heading_variance;
  copy3(o.gyro_bias, f.gyro_bias);
  copy3(o.accel_bias, f.accel_bias);
  o.fused_heading_rad = fused_heading;
  o.fused_heading_variance_rad2 = fused_variance;
  o.fused_heading_absolute = fused_absolute ? 1 : 0;
  o.rest_heading_correction_rad = f.rest_heading_correction_rad;
  copy3(o.rest_position_correction, f.rest_position_correction);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o.gyro_bias_covariance[3 * r + c] = f.gyro_bias_covariance(r, c);
  return o;
}

void to_abi_samples(std::span<const NavigatedSample> samples, std::vector<pdrnav_imu_sample>& out) {
  out.resize(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    pdrnav_imu_sample& o = out[i];
    o = pdrnav_imu_sample{};
    const ImuSample& raw = samples[i].raw;
    o.t = raw.t;
    copy3(o.gyro, raw.gyro);
    copy3(o.accel, raw.accel);
    copy3(o.mag, raw.mag);
    o.has_mag = raw.has_mag ? 1 : 0;
    copy_wxyz(o.attitude_wxyz, samples[i].attitude);
    o.stance = samples[i].stance ? 1 : 0;
  }
}

pdrnav_samples abi_samples_view(const std::vector<pdrnav_imu_sample>& samples) {
  pdrnav_samples span{};
  span.struct_size = sizeof span;
  span.sample_size = sizeof(pdrnav_imu_sample);
  span.data = samples.data();
  span.count = samples.size();
  return span;
}

pdrnav_aid_report abi_aid_report(bool active, const char* instance_name, const char* type,
                                 const pdrnav_heading_output* output) {
  pdrnav_aid_report r{};
  r.struct_size = sizeof r;
  r.active = active ? 1 : 0;
  r.instance_name = instance_name;
  r.type = type;
  r.output = output;
  return r;
}

pdrnav_aid_reports abi_aid_reports(const std::vector<pdrnav_aid_report>& reports, const char* current_context,
                                   bool automatic) {
  pdrnav_aid_reports all{};
  all.struct_size = sizeof all;
  all.report_size = sizeof(pdrnav_aid_report);
  all.data = reports.data();
  all.count = reports.size();
  all.current_context = current_context;
  all.automatic = automatic ? 1 : 0;
  return all;
}

void AbiAidReports::assign(std::span<const AidReport> from) {
  outputs.resize(from.size());
  reports.resize(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    outputs[i] = to_abi_output(*from[i].output);
    reports[i] = abi_aid_report(from[i].active, from[i].instance->c_str(), from[i].type->c_str(), &outputs[i]);
  }
}

pdrnav_heading_output to_abi_output(const HeadingOutput& h) {
  pdrnav_heading_output o{};
  o.struct_size = sizeof o;
  o.kind = h.kind == HeadingOutput::Kind::absolute_heading     ? PDRNAV_OUTPUT_ABSOLUTE_HEADING
           : h.kind == HeadingOutput::Kind::heading_correction ? PDRNAV_OUTPUT_HEADING_CORRECTION
                                                               : PDRNAV_OUTPUT_NONE;
  o.heading_rad = h.heading_rad;
  o.variance_rad2 = h.variance_rad2;
  o.flags = h.flags;
  // The SDK's own boundary helpers: the same cutting rules as a C++ plugin's output.
  sdk::detail::copy_text(o.status, sizeof o.status, h.status);
  o.value_count = sdk::detail::copy_values(h.values, o.values);
  return o;
}

std::string footfall_where(std::uint64_t index, double t) {
  std::ostringstream s;
  s << "at footfall " << index << " (t = " << t << " s)";
  return s.str();
}

}  // namespace pdrnav
