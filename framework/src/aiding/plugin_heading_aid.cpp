#include "pdrnav/aiding/plugin_heading_aid.hpp"

#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>

#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/sdk/angles.hpp"

namespace pdrnav {

namespace {

void copy3(double* out, const Eigen::Vector3d& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

pdrnav_footfall to_abi(const Footfall& f, double fused_heading, double fused_variance, bool fused_absolute) {
  pdrnav_footfall o{};
  o.struct_size = sizeof o;
  o.stance_samples = f.stance_samples;
  o.index = f.index;
  o.t = f.t;
  o.stance_start_t = f.stance_start_t;
  copy3(o.position, f.position);
  copy3(o.velocity, f.velocity);
  o.attitude_wxyz[0] = f.attitude.w();
  o.attitude_wxyz[1] = f.attitude.x();
  o.attitude_wxyz[2] = f.attitude.y();
  o.attitude_wxyz[3] = f.attitude.z();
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
  return o;
}

std::string fixed_text(const char* s, std::size_t size) { return std::string(s, strnlen(s, size)); }

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}


}  // namespace

PluginHeadingAid::PluginHeadingAid(std::shared_ptr<const PluginLibrary> library, std::string instance_name,
                                   std::unique_ptr<PluginHostServices> host)
    : library_(std::move(library)), host_(std::move(host)), name_(std::move(instance_name)) {
  instance_ = library_->descriptor().create(host_->table());
  if (!instance_) {
    // A wrong-typed parameter is the likeliest cause; its FILE:LINE beats the plugin's words.
    const std::string why = !host_->config_problem().empty() ? host_->config_problem()
                            : !host_->last_error().empty()   ? host_->last_error()
                                                             : "no reason logged";
    throw PluginError(name_, "create failed (" + library_->info().path + "): " + why);
  }
}

PluginHeadingAid::~PluginHeadingAid() {
  if (instance_) library_->descriptor().destroy(instance_);
}

void PluginHeadingAid::fail(const std::string& what) const {
  throw PluginError(name_, "(" + library_->info().name + ") " + what);
}

void PluginHeadingAid::check_call(std::int32_t rc, const char* call) const {
  if (rc == PDRNAV_OK) return;
  std::string what = std::string(call) + " failed";
  if (footfall_index_ || footfall_t_ != 0.0)
    what += " at footfall " + std::to_string(footfall_index_) + " (t = " + number_text(footfall_t_) + " s)";
  what += ": " + (host_->last_error().empty() ? std::string("no reason logged") : host_->last_error());
  fail(what);
}

void PluginHeadingAid::seed(double fused_heading_rad, double variance_rad2) {
  const auto& d = library_->descriptor();
  if (!d.seed) return;
  host_->clear_last_error();
  check_call(d.seed(instance_, fused_heading_rad, variance_rad2), "seed");
}

void PluginHeadingAid::set_active(bool active) {
  const auto& d = library_->descriptor();
  if (!d.set_active) return;
  host_->clear_last_error();
  check_call(d.set_active(instance_, active ? 1 : 0), "set_active");
}

HeadingOutput PluginHeadingAid::on_footfall(const Footfall& footfall, std::span<const NavigatedSample> samples,
                                            double fused_heading_rad, double fused_variance_rad2,
                                            bool fused_absolute) {
  footfall_index_ = footfall.index;
  footfall_t_ = footfall.t;
  const pdrnav_footfall in = to_abi(footfall, fused_heading_rad, fused_variance_rad2, fused_absolute);

  samples_.resize(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    pdrnav_imu_sample& o = samples_[i];
    o = pdrnav_imu_sample{};
    const ImuSample& raw = samples[i].raw;
    o.t = raw.t;
    copy3(o.gyro, raw.gyro);
    copy3(o.accel, raw.accel);
    copy3(o.mag, raw.mag);
    o.has_mag = raw.has_mag ? 1 : 0;
    const Eigen::Quaterniond& q = samples[i].attitude;
    o.attitude_wxyz[0] = q.w();
    o.attitude_wxyz[1] = q.x();
    o.attitude_wxyz[2] = q.y();
    o.attitude_wxyz[3] = q.z();
    o.stance = samples[i].stance ? 1 : 0;
  }
  pdrnav_samples span{};
  span.struct_size = sizeof span;
  span.sample_size = sizeof(pdrnav_imu_sample);
  span.data = samples_.data();
  span.count = samples_.size();

  pdrnav_heading_output out{};
  out.struct_size = sizeof out;
  host_->set_data_time(footfall.t);
  host_->clear_last_error();
  check_call(library_->descriptor().on_footfall(instance_, &in, &span, &out), "on_footfall");

  HeadingOutput r;
  const std::string at = "at footfall " + std::to_string(footfall.index) + " (t = " + number_text(footfall.t) + " s)";
  switch (out.kind) {
    case PDRNAV_OUTPUT_NONE: r.kind = HeadingOutput::Kind::none; break;
    case PDRNAV_OUTPUT_ABSOLUTE_HEADING: r.kind = HeadingOutput::Kind::absolute_heading; break;
    case PDRNAV_OUTPUT_HEADING_CORRECTION: r.kind = HeadingOutput::Kind::heading_correction; break;
    default: fail("on_footfall returned unknown output kind " + std::to_string(out.kind) + " " + at);
  }
  if (r.kind != HeadingOutput::Kind::none) {
    if (!std::isfinite(out.heading_rad))
      fail("on_footfall returned a non-finite heading (" + number_text(out.heading_rad) + ") " + at);
    if (!std::isfinite(out.variance_rad2) || !(out.variance_rad2 > 0.0))
      fail("on_footfall returned a variance that is not finite and positive (" + number_text(out.variance_rad2) +
           ") " + at);
    double h = out.heading_rad;
    if (r.kind == HeadingOutput::Kind::absolute_heading) {
      h = angles::wrap_two_pi(h);
    } else {
      h = angles::wrap_pi(h);
      if (h <= -std::numbers::pi) h += angles::kTwoPi;  // the documented (-pi, pi]
    }
    r.heading_rad = h;
    r.variance_rad2 = out.variance_rad2;
  }
  if (out.value_count > PDRNAV_MAX_VALUES)
    fail("on_footfall returned value_count " + std::to_string(out.value_count) + " > " +
         std::to_string(PDRNAV_MAX_VALUES) + " " + at);
  r.flags = out.flags;
  r.status = fixed_text(out.status, sizeof out.status);
  r.values.reserve(out.value_count);
  for (std::uint32_t i = 0; i < out.value_count; ++i)
    r.values.emplace_back(fixed_text(out.values[i].name, sizeof out.values[i].name), out.values[i].value);
  return r;
}

}  // namespace pdrnav
