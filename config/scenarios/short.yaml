# Scenario "short": 5 minutes around a park in Perth, for tests and quick checks.
# Schema (every key; docs/simulator.md has the full description and units):
#   name, seed (sensor errors and noise; --seed overrides), rate_hz (60-1000, default 200)
#   site: {lat_deg, lon_deg, alt_m, date: YYYY-MM-DD}  -> IGRF-14 field
#   start_heading_deg: compass heading of the first step
#   gait: {speed_mps, reference_speed_mps, stride_time_s, stance_fraction, min_stance_s,
#          max_stance_s, clearance_m, toe_off_pitch_deg, heel_strike_pitch_deg, roll_deg,
#          heel_strike_g, heel_strike_hz, heel_strike_s, foot_flat_s, turn_pivot_fraction,
#          heel_rocker_fraction, forefoot_rocker_fraction, midstance_roll_deg_s,
#          midstance_roll_fraction, rollover_radius_m, sensor_height_m, sensor_ahead_m,
#          stance_wobble_deg_s, stance_wobble_hz, rest_creep_tilt_deg, rest_creep_turn_deg,
#          rest_creep_period_s, start_still_s, end_still_s}
#   imu: {errors: true, gyro: {...}, accel: {...}}       (defaults: Memsense nIMU)
#   magnetometer: {errors, noise_uT, hard_iron_uT | hard_iron_sigma_uT, soft_iron_sigma,
#                  misalignment_deg, range_uT, lsb_uT, sensor_seed (iron and misalignment
#                  from this seed alone: the same sensor for every --seed)}
#   segments: list of {type: straight|arc|circle|waypoints|trail|stairs|stop|lift, context, speed_mps, ...}
#   anomalies: list of {type: dipole|dipole_field|rail, name, ...}
name: short
seed: 1
site: {lat_deg: -31.9398, lon_deg: 115.9665, alt_m: 20, date: 2025-08-16}
start_heading_deg: 20
gait: {start_still_s: 10, end_still_s: 5}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: right, speed_mps: 1.1, context: outdoor}
  - {type: stop, duration_s: 3}
  - {type: straight, length_m: 60, heading_deg: 20}
  - {type: arc, radius_m: 25, angle_deg: 90}
  - {type: straight, length_m: 40, climb_m: 2, speed_mps: 1.7}
  - {type: stairs, steps: 12, direction: up}
  - {type: straight, length_m: 30}
  - {type: stop, duration_s: 5}
  - {type: waypoints, points_m: [[0, -25], [-20, -25], [-20, -40]]}
  - {type: trail, length_m: 80, climb_m: -3, seed: 3, speed_mps: 1.2}
  - {type: stairs, steps: 12, direction: down, heading_deg: 200}
  - {type: arc, radius_m: 10, angle_deg: -180, speed_mps: 1.0}
anomalies:
  - {type: dipole, name: manhole cover, at_path_m: 50, lateral_m: 0.2, depth_m: 0.3, moment_Am2: [1, 0, 6]}
  - {type: dipole, name: water pipe, at_path_m: 170, lateral_m: -1.0, depth_m: 0.8, moment_Am2: [10, 5, 0]}
