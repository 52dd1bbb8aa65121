#pragma once
// A walk scenario for the simulator: where and when (site, date), how the walker moves
// (gait), the sensor's error model, the magnetic anomalies and the path as a list of
// segments. Loaded from YAML (schema: docs/simulator.md, config/scenarios/*.yaml); every
// value is converted to SI here, once. Compound segments (circle, waypoints, trail) are
// expanded into primitives (line, arc, stairs, stop) at load time, so the path is fixed by
// the file alone: the run seed changes the sensor noise and errors, never the path.
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pdrnav/geo/site_field.hpp"

namespace pdrnav::sim {

// Where and when: the same type a deployment's `site:` uses (geo/site_field.hpp).
using Site = geo::Site;

// Gait at the reference speed; stride time scales with sqrt(reference / speed), stance and
// pitch amplitudes follow (stance clamped to [min, max]).
struct GaitParameters {
  double speed_mps = 1.4;            // default pace of walking segments
  double reference_speed_mps = 1.4;  // the pace the figures below describe
  double stride_time_s = 1.05;       // one full gait cycle of the instrumented foot
  double stance_fraction = 0.4;      // ground-contact part of the cycle (heel strike to toe-off)
  double min_stance_s = 0.3;
  double max_stance_s = 0.6;
  double clearance_m = 0.06;          // extra sensor height at mid-swing
  double toe_off_pitch_rad = 0.70;    // 40 deg, toe down
  double heel_strike_pitch_rad = 0.35;  // 20 deg, toe up
  double roll_rad = 0.05;             // 3 deg eversion bump in swing
  double heel_strike_g = 3.0;         // peak of the impact burst
  double heel_strike_hz = 40.0;
  double heel_strike_s = 0.05;        // burst duration
  double foot_flat_s = 0.08;          // from the burst to heel strike
  // The rolling foot: a rigid foot that rolls without slipping over a circular roll-over
  // shape (radius rollover_radius_m, the foot-and-shoe's effective rocker) from heel strike
  // to foot-flat (heel rocker) and from heel-off to toe-off (forefoot rocker), with the
  // sensor sensor_height_m above the contact (it moves forward at that height times the
  // pitch rate, as a point on a wheel does), flat and still in between. A zero-velocity
  // update on the rolling parts must not erase that motion.
  double heel_rocker_fraction = 0.35;     // of the ground contact (heel strike to toe-off)
  double forefoot_rocker_fraction = 0.55;
  // Each rocker's part next to foot-flat is a slow roll at up to this rate (a foot on the
  // ground keeps rolling slowly; it is still for a moment only).
  double midstance_roll_rad_s = 0.45;
  double midstance_roll_fraction = 0.5;   // of each rocker
  double rollover_radius_m = 0.3;
  double sensor_height_m = 0.07;          // above the sole's contact point at foot-flat
  double sensor_ahead_m = 0.0;            // ahead of that contact point, along the foot
  // Micro-motion of the flat foot (a rocking on the floor about the sole below the sensor): peak rate and frequency.
  double stance_wobble_rad_s = 0.15;
  double stance_wobble_hz = 4.0;
  // A flat foot's slow creep (weight shifting): peak angle about the level axes (pitch, roll)
  // and about the vertical, and its period. Over a rest it wanders and comes back (a standing
  // start begins displaced); a walking stance's foot-flat is too short for it to show
  // (foot_trajectory.cpp). The tilt is the real walks' (their start rests tilt by 0.07-1 deg in
  // 1.4-2.9 s, docs/accuracy.md); the turn is off by default: in a real log it cannot be told
  // from the vertical gyro bias, so nothing says how large it is.
  double rest_creep_tilt_rad = 0.25 * std::numbers::pi / 180.0;
  double rest_creep_turn_rad = 0.0;
  double rest_creep_period_s = 4.0;
  double turn_pivot_fraction = 0.3;   // share of a corner turned in stance, on the ball of the foot (rest in swing)
  double start_still_s = 10.0;        // standing still before the first step (alignment)
  double end_still_s = 5.0;
};

// One sensor triad's errors, SI. measured = (I + diag(scale) + misalignment) true + bias
// + white noise; then saturated at +-range and quantised to lsb (0 = off).
struct TriadErrors {
  double noise_density = 0.0;         // per sqrt(Hz): rad/s/sqrt(Hz) or m/s^2/sqrt(Hz)
  double bias_turn_on_sigma = 0.0;    // constant per run, 1 sigma per axis
  double bias_instability_sigma = 0.0;  // first-order Gauss-Markov, steady-state 1 sigma
  double bias_correlation_s = 600.0;
  double bias_random_walk = 0.0;      // per sqrt(s)
  double scale_factor_sigma = 0.0;    // fraction
  double misalignment_sigma = 0.0;    // rad, each off-diagonal element
  double range = 0.0;                 // saturation, 0 = none
  double lsb = 0.0;
};

// How a sample relates to the motion: `point` reads the rate and specific force at the
// sample's instant (an ideal sampler with no anti-alias filter: a heel strike's 40 Hz burst
// aliases at 60-100 Hz); `average` is their mean over the sample interval centred on it (a
// sensor that samples fast inside and outputs the mean, as oversampling MEMS and
// delta-angle/delta-velocity IMUs do).
enum class ImuSampling { point, average };
const char* imu_sampling_name(ImuSampling s);
std::optional<ImuSampling> imu_sampling_from_name(std::string_view name);  // "point" | "average"

// Samples lost on the way to the logger (a radio link's dropouts): gaps in imu.csv, starting
// as a Poisson process with exponentially distributed lengths. The truth keeps every sample.
// Not a sensor error: --ideal leaves it on. Off by default.
struct DropoutParameters {
  double per_minute = 0.0;  // mean number of gaps per minute (0: none)
  double mean_s = 0.2;      // their mean length
  double max_s = 1.0;       // the longest
};

struct ImuErrorParameters {
  bool enabled = true;
  ImuSampling sampling = ImuSampling::point;
  DropoutParameters dropouts;
  TriadErrors gyro;
  TriadErrors accel;
  ImuErrorParameters();  // the Memsense nIMU defaults (docs/simulator.md)
};

struct MagnetometerParameters {
  bool enabled = true;
  double noise_uT = 0.3;
  double hard_iron_sigma_uT = 10.0;
  bool hard_iron_given = false;
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();
  double soft_iron_sigma = 0.03;  // symmetric perturbation of the identity, each element
  double misalignment_sigma_rad = 0.0087;  // 0.5 deg about each axis, relative to the IMU
  double range_uT = 800.0;
  double lsb_uT = 0.0;
  // Draw hard iron, soft iron and misalignment from this seed alone (the same physical
  // sensor for every run seed, as one boot is reused walk after walk); unset: from the run
  // seed, like the noise.
  std::optional<std::uint64_t> sensor_seed;
};

struct AnomalySpec {
  enum class Type { dipole, dipole_field, rail };
  Type type = Type::dipole;
  std::string name;
  std::string where;  // FILE:LINE, for messages
  // dipole: a fixed position, or a place on the path
  bool has_position = false;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double at_path_m = 0.0;   // horizontal distance along the walked path
  double lateral_m = 0.0;   // to the right of the walking direction
  double depth_m = 0.3;     // below the ground at that point
  Eigen::Vector3d moment_Am2 = Eigen::Vector3d(0.0, 0.0, 5.0);
  // dipole_field / rail: a region given by points or by the footprint of a context
  std::string context;
  std::vector<Eigen::Vector3d> points_m;
  // dipole_field of a context: over its footsteps' bounding box (box), or only within
  // margin_m of its footsteps, under each floor walked (steps: floor slabs, per storey)
  enum class Footprint { box, steps };
  Footprint footprint = Footprint::box;
  double margin_m = 3.0;
  double density_per_m2 = 0.3;
  double moment_sigma_Am2 = 3.0;
  double z_min_m = -0.6, z_max_m = 3.0;  // dipole heights relative to the floor
  double min_distance_m = 0.3;  // softening: no point comes closer to a dipole than this
  std::uint64_t seed = 1;
  // rail
  double amplitude_uT = 5.0;
  double wavelength_m = 40.0;
  double decay_m = 2.0;
  double height_m = -0.2;
  double current_A = 0.0;
};

struct Segment {
  enum class Type { line, arc, stairs, stop, lift };
  Type type = Type::line;
  std::string context;
  std::string where;
  double speed_mps = 0.0;  // 0 = the gait default
  double length_m = 0.0;   // horizontal
  bool has_heading = false;
  double heading_rad = 0.0;  // ENU yaw (counter-clockwise from east)
  double climb_m = 0.0;
  double curvature = 0.0;    // arc: 1/m, positive counter-clockwise (left)
  int steps = 0;             // stairs
  double duration_s = 0.0;   // stop; lift: each raise and lower
  double lift_height_m = 0.0;  // lift: the foot raised this high and put down where it was
  double rest_s = 0.0;       // lift: standing between lifts
  bool calibration = false;  // a calibration circle
};

struct Scenario {
  std::string name;
  std::string file;
  std::uint64_t seed = 1;
  double rate_hz = 200.0;
  Site site{-31.9398, 115.9665, 0.0, "2025-08-16"};  // default: Perth
  GaitParameters gait;
  ImuErrorParameters imu;
  MagnetometerParameters magnetometer;
  double start_heading_rad = 1.5707963267948966;  // ENU yaw of the first step (north)
  std::vector<std::string> contexts;  // names in order of first use; indices below
  std::vector<Segment> segments;
  std::vector<AnomalySpec> anomalies;

  // Throws ConfigError "FILE:LINE: key.path: what" for any bad or unknown key.
  static Scenario load(const std::string& path);
  static Scenario parse(const std::string& text, const std::string& origin);
  int context_index(const std::string& name) const;
};

}  // namespace pdrnav::sim
