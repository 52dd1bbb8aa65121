#pragma once
// Tuning of the PDR core. Plain values with SI units in their names; defaults are the
// shipped configuration (config/reference.yaml documents each one). The YAML mapping is in
// config/pipeline_config.cpp so the core does not depend on any file format.
#include <numbers>

namespace pdrnav {

// Alignment on the first stance (initial_alignment.hpp); "still" is the detector's base test.
struct AlignmentParameters {
  double duration_s = 0.4;             // a rest this long aligns at once
  double min_stance_s = 0.1;           // else the first still period this long aligns when it ends
  double max_accel_dev_mps2 = 0.6;     // | |mean f| - g | above this: not a foot on the ground, try again
  double initial_heading_deg = 0.0;    // compass heading of body x at the start
};

struct TimingParameters {
  double max_gap_s = 0.02;             // larger forward steps are counted as gaps
  double max_step_s = 0.05;            // longest step ever integrated at once (after a gap)
  double min_dt_fraction = 0.5;        // a repeated timestamp advances by this x nominal dt
  // A step back this long is a clock jump (a new segment), not a late row: out-of-order rows
  // are late by a few samples, a restarted or stepped clock by seconds.
  double clock_jump_s = 1.0;
  // Below this rate a stance (0.1-0.2 s at a brisk walk) holds too few samples for the
  // detector's window and the stance update: the track would be silently wrong.
  double min_rate_hz = 40.0;
  // A gap in the samples is bridged with the walker's last stride (gap_bridge.hpp) up to this
  // long (0: never), and while walking up to one stride period: beyond a stride what the
  // walker did differently (a turn, a change of pace, a stop) outweighs what the template
  // repeats (docs/accuracy.md, "Gaps in the samples"). 1.5 s is a slow walker's stride.
  double max_bridge_s = 1.5;
  // The bridged stride repeats the last one's turn; a walker may turn otherwise: the heading
  // variance grows by (this x the gap)^2. A stride's heading scatters by ~2 deg, a corner
  // turns 90 deg in 1-2 s: 5 deg per second of gap is a walker who keeps roughly on.
  double bridge_heading_sigma_rad_s = 5.0 * std::numbers::pi / 180.0;
};

struct DetectorParameters {
  double window_s = 0.025;             // SHOE window (at least 3 samples)
  double sigma_accel_mps2 = 0.01;      // SHOE normalisation (Skog et al. 2010)
  double sigma_gyro_rad_s = 0.1 * std::numbers::pi / 180.0;
  double threshold = 2.0e5;            // base gamma: floor of the adaptive one (catches rolling running stances)
  bool adaptive = true;                // raise gamma with the recent gait (causal)
  double adaptive_max_threshold = 1.0e9;
  double adaptive_fraction = 0.3;      // gamma = valley + fraction * (peak - valley), log10 domain
  double adaptive_horizon_s = 1.0;     // valley/peak memory: about one gait cycle, so a pace change is followed within a stride
  double min_stance_s = 0.03;          // shorter still periods are not footfalls
  // Velocity prior (after Wahlstrom et al. 2019): SHOE cannot tell a foot that coasts through
  // mid-swing without turning from one at rest. A new stance is accepted only while the INS
  // velocity is consistent with zero, v^T (P_vv + R)^-1 v <= velocity_gate_chi2. As P_vv grows
  // after a missed stance the gate opens by itself, so a drifted velocity cannot lock the ZUPT
  // out. 0 disables the gate.
  double velocity_gate_chi2 = 16.0;
  // ... unless the INS's own error model is wrong: a swing the gyro clipped beyond its known
  // range, or an aliased heel strike, leaves a velocity error P_vv never admits, and the gate
  // would then refuse every stance after it (a walk lost for good). No swing lasts seconds,
  // so once no footfall has been accepted for velocity_gate_max_s the gate yields: the next
  // still period is a stance, its velocity uncertain by the velocity itself. 0 = never.
  double velocity_gate_max_s = 3.0;
  // A stance needs a foot that is still, not slow: a foot raised or slid slowly is as quiet to
  // SHOE as one at rest, and the updates would erase its motion. Once a stance has lasted
  // stance_motion_window_s, the velocity its updates took out over the last window (their
  // velocity corrections summed: what the sensor would otherwise have gained) must stay
  // below stance_max_velocity_mps, the fastest a foot on the ground moves (its rolling);
  // beyond it the stance ends and those updates are taken back, giving the motion to the
  // INS. 0 disables it.
  double stance_motion_window_s = 0.5;
  double stance_max_velocity_mps = 0.2;
};

struct FilterParameters {
  double gravity_mps2 = 9.80665;       // 0: use |f| measured during alignment
  double accel_noise_mps2 = 0.08;      // inflated over datasheets; larger makes ZUPTs pull stance positions back (short strides)
  double gyro_noise_rad_s = 0.5 * std::numbers::pi / 180.0;
  double accel_bias_walk_mps2_sqrt_s = 1e-4;
  double gyro_bias_walk_rad_s_sqrt_s = 1e-5;
  double zupt_noise_mps = 0.01;
  // The stance measurement is the rolling contact (error_state_filter.hpp): the sensor moves
  // at h (w_y, -w_x, 0) while the foot rolls over its sole. The rolling height h starts at
  // rolling_height_m with rolling_height_sigma_m and is estimated from the stances (0 sigma:
  // fixed). What the model leaves out (a yaw about a contact away from the sensor, the
  // vertical part of the roll) grows the noise by this lever arm times |w|.
  double rolling_height_m = 0.05;
  double rolling_height_sigma_m = 0.05;
  double rolling_height_walk_m_sqrt_s = 1e-4;
  double zupt_lever_arm_m = 0.15;
  bool zaru = true;                    // zero yaw-rate update in rests
  // A walking foot's stance is never still to a gyro: it wobbles at 0.01-0.05 rad/s and at
  // turns its rate passes through zero, so a ZARU there would learn the wobble as bias. The
  // ZARU runs only in rests: the one that the walk starts with, and any stance that has
  // lasted zaru_min_stance_s (a walker who stops); stride stances are shorter. It constrains
  // only the vertical rate: a foot's tilting creep shows in its accelerometers, and the
  // ZUPT's tilt coupling tells it from bias; a yaw shows nowhere else.
  double zaru_min_stance_s = 1.5;
  // A resting foot creeps and settles, and that motion is correlated over tenths of a second:
  // the ZARU takes one measurement per block of zaru_block_s (the block's mean rate), not one
  // per sample, so what it learns grows with the rest's duration, not with the sample rate.
  // Its 1-sigma is the larger of zaru_noise_rad_s, how fast a resting foot may creep about the
  // vertical (the stillest rests of the LORD walks repeat their mean vertical rate to
  // 0.03-0.04 deg/s from one 0.4-s window to the next), and the white-noise sigma of the
  // block's mean (its scatter over sqrt(n)).
  double zaru_block_s = 0.1;
  double zaru_noise_rad_s = 0.05 * std::numbers::pi / 180.0;
  // A clipped gyro loses rotation the filter cannot see. A run of n samples at or above
  // gyro_saturation_rad_s (from the sensor profile's range; 0: never) on one axis grows the
  // attitude variance along that body axis to (saturated_rate_sigma_rad_s * n dt)^2 (one
  // sign of error, so it adds up linearly), letting the next ZUPT correct the tilt and,
  // through the correlation, the heading that the clip spoiled.
  double gyro_saturation_rad_s = 0.0;
  double saturated_rate_sigma_rad_s = 10.0;
  // A clipped accelerometer (a heel strike beyond the range) loses specific force of one
  // sign. A run of n samples with an axis at or above accel_saturation_mps2 (from the sensor
  // profile's accel_range_g; 0: never) grows the velocity variance to
  // (saturated_accel_sigma_mps2 * n dt)^2, so the velocity gate still lets the stance that
  // follows in; and a clipped sample is never taken for a still foot.
  double accel_saturation_mps2 = 0.0;
  double saturated_accel_sigma_mps2 = 50.0;
  double initial_tilt_sigma_rad = 1.0 * std::numbers::pi / 180.0;
  double initial_heading_sigma_rad = 0.1 * std::numbers::pi / 180.0;
  double initial_accel_bias_sigma_mps2 = 0.05;
  // The gyro bias starts at zero (initial_alignment.hpp) with this prior: the turn-on bias of
  // the factory-calibrated MEMS IMUs foot-mounted locators use (a few hundredths to a tenth of
  // a deg/s). Much looser lets the first stances after a start in motion "explain" their
  // velocity error with a bias of degrees per second; a sensor profile may state its own
  // (gyro_bias_deg_s).
  double initial_gyro_bias_sigma_rad_s = 0.1 * std::numbers::pi / 180.0;
};

struct PdrParameters {
  AlignmentParameters alignment;
  TimingParameters timing;
  DetectorParameters detector;
  FilterParameters filter;
};

}  // namespace pdrnav
