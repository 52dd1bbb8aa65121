#pragma once
// Tuning of the PDR core. Plain values with SI units in their names; defaults are the
// shipped configuration (config/reference.yaml documents each one). The YAML mapping is in
// config/pipeline_config.cpp so the core does not depend on any file format.
#include <numbers>

namespace pdrnav {

struct AlignmentParameters {
  double duration_s = 0.4;             // stillness needed before navigation starts
  double max_gyro_rad_s = 0.05;        // |w| above this restarts it (a foot creeping at 0.1 rad/s would bias the gyro)
  double max_accel_dev_mps2 = 0.6;     // | |f| - g | above this restarts it
  double initial_heading_deg = 0.0;    // compass heading of body x at the start
};

struct TimingParameters {
  double max_gap_s = 0.02;             // larger forward steps are counted as gaps
  double max_step_s = 0.05;            // longest step ever integrated at once (after a gap)
  double min_dt_fraction = 0.5;        // a repeated timestamp advances by this x nominal dt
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
  // velocity is consistent with zero, v^T (P_vv + R)^-1 v <= velocity_gate_chi2, or once the
  // detector has insisted for override_s. As P_vv grows after a missed stance the gate
  // opens by itself, so a drifted velocity cannot lock the ZUPT out. 0 disables the gate.
  double velocity_gate_chi2 = 16.0;
  double override_s = 0.08;
};

struct FilterParameters {
  double gravity_mps2 = 9.80665;       // 0: use |f| measured during alignment
  double accel_noise_mps2 = 0.08;      // inflated over datasheets; larger makes ZUPTs pull stance positions back (short strides)
  double gyro_noise_rad_s = 0.5 * std::numbers::pi / 180.0;
  double accel_bias_walk_mps2_sqrt_s = 1e-4;
  double gyro_bias_walk_rad_s_sqrt_s = 1e-5;
  double zupt_noise_mps = 0.01;
  // A rolling foot is not at rest: the sensor sits r away from the heel/toe pivot and moves
  // at |w x r|. The ZUPT noise grows by this lever arm times |w|, so the heel-strike and
  // toe-off ends of a stance do not pull the stride short.
  double zupt_lever_arm_m = 0.15;
  bool zaru = true;                    // zero angular rate update while still
  // A walking foot's stance is never still to the ZARU's noise: it wobbles at 0.01-0.05
  // rad/s and at turns its rate passes through zero, so a ZARU there learns the wobble as
  // bias (several degrees of heading on a return leg). The rest that continues the initial
  // alignment is the one stance known to be a rest, and its ZARU is what repairs an
  // alignment made on a settling foot (the ZUPT's tilt coupling tells creep from bias).
  // ... so the ZARU runs only in rests: the one that continues the alignment, and any stance
  // that has lasted zaru_min_stance_s (a walker who stops). Stride stances are shorter.
  double zaru_min_stance_s = 1.5;
  double zaru_noise_rad_s = 0.2 * std::numbers::pi / 180.0;
  double zaru_max_rate_rad_s = 0.08;   // only when the foot barely turns (a rolling foot would corrupt the bias)
  // A clipped gyro loses rotation the filter cannot see. A run of n samples at or above
  // gyro_saturation_rad_s (from the sensor profile's range; 0: never) on one axis grows the
  // attitude variance along that body axis to (saturated_rate_sigma_rad_s * n dt)^2 (one
  // sign of error, so it adds up linearly), letting the next ZUPT correct the tilt and,
  // through the correlation, the heading that the clip spoiled.
  double gyro_saturation_rad_s = 0.0;
  double saturated_rate_sigma_rad_s = 10.0;
  double initial_tilt_sigma_rad = 1.0 * std::numbers::pi / 180.0;
  double initial_heading_sigma_rad = 0.1 * std::numbers::pi / 180.0;
  double initial_accel_bias_sigma_mps2 = 0.05;
  double initial_gyro_bias_sigma_rad_s = 0.05 * std::numbers::pi / 180.0;
};

struct PdrParameters {
  AlignmentParameters alignment;
  TimingParameters timing;
  DetectorParameters detector;
  FilterParameters filter;
};

}  // namespace pdrnav
