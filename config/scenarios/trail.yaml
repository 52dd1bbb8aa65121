# Scenario "trail": a mountain trail like Stone Wall Peak (Cuyamaca, California): 3.2 km
# out and back with ~260 m of climb, a calibration circle near the start, ~50 min.
# Schema: see short.yaml's header and docs/simulator.md.
name: trail
seed: 1
site: {lat_deg: 32.9645, lon_deg: -116.5785, alt_m: 1500, date: 2025-10-01}
start_heading_deg: 340
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: straight, length_m: 25, context: outdoor}
  - {type: circle, radius_m: 3.5, turns: 1, direction: right, speed_mps: 1.0}
  - {type: stop, duration_s: 5}
  - {type: trail, length_m: 1560, climb_m: 260, seed: 11, speed_mps: 0.85, min_radius_m: 12, max_radius_m: 80}
  - {type: stop, duration_s: 60}
  - {type: arc, radius_m: 4, angle_deg: 180}
  - {type: trail, length_m: 1560, climb_m: -260, seed: 12, speed_mps: 1.15, min_radius_m: 12, max_radius_m: 80}
  - {type: straight, length_m: 25}
anomalies:
  - {type: dipole, name: culvert pipe, at_path_m: 600, lateral_m: 0.5, depth_m: 0.6, moment_Am2: [20, 0, 10]}
  - {type: dipole, name: survey marker, at_path_m: 1605, lateral_m: 1.0, depth_m: 0.1, moment_Am2: [0, 0, 1]}
