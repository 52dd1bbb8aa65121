# Scenario "building": an outdoor approach with a calibration circle, ~10 min in a steel
# building whose corridors run at 35 deg to north (stairs to the first floor and back),
# then out and on. The building's steel is a dense random dipole field over its footprint.
# Schema: see short.yaml's header and docs/simulator.md.
name: building
seed: 1
site: {lat_deg: -31.9505, lon_deg: 115.8605, alt_m: 15, date: 2025-08-16}
start_heading_deg: 35
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: left, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 3}
  - {type: straight, length_m: 80, heading_deg: 35}
  - {type: arc, radius_m: 15, angle_deg: 90}
  - {type: straight, length_m: 30}
  - {type: waypoints, context: indoor, speed_mps: 1.2, frame_heading_deg: 35,
     points_m: [[20, 0], [20, 40], [60, 40], [60, 0], [40, 0], [40, 25], [25, 25]]}
  - {type: stairs, steps: 20, direction: up, heading_deg: 305}
  - {type: waypoints, frame_heading_deg: 35, points_m: [[-6, 0], [-6, -15], [30, -15], [30, 5], [-6, 5], [-6, 1]]}
  - {type: stop, duration_s: 20}
  - {type: stairs, steps: 20, direction: down, heading_deg: 125}
  - {type: waypoints, frame_heading_deg: 35, points_m: [[0, -20], [-35, -20], [-35, 20], [-50, 20], [-50, 50], [0, 50], [0, 25], [-20, 25]]}
  - {type: waypoints, frame_heading_deg: 35, points_m: [[0, -25], [-25, -25], [-25, -5], [0, -5], [0, 15]]}
  - {type: waypoints, frame_heading_deg: 35, points_m: [[35, 0], [35, -45], [-20, -45]]}
  - {type: straight, length_m: 60, heading_deg: 215, context: outdoor}
  - {type: arc, radius_m: 20, angle_deg: -120}
  - {type: straight, length_m: 100}
anomalies:
  - {type: dipole_field, name: steel building, context: indoor, margin_m: 4, density_per_m2: 0.15,
     moment_sigma_Am2: 4, z_min_m: -0.5, z_max_m: 3.5, seed: 7}
  - {type: dipole, name: manhole cover, at_path_m: 60, lateral_m: 0.1, depth_m: 0.25, moment_Am2: [2, -1, 5]}
