# Scenario "office": an outdoor approach with a calibration circle, ~11 min in an office
# block at 72 deg to north (Helsinki: dip 73 deg): many short corridors with 4-8 m detours
# into rooms, a 60-s wait, stairs to the first floor and back, a second stop, then out and on.
# Catches a heading aid that needs long legs, or loses the grid over a long wait.
# Building frame of the waypoints: +y along 72 deg, origin where each waypoints segment starts.
# Schema: see short.yaml's header and docs/simulator.md.
name: office
seed: 1
site: {lat_deg: 60.1699, lon_deg: 24.9384, alt_m: 10, date: 2026-03-10}
start_heading_deg: 250
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 11}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: right, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 4}
  - {type: straight, length_m: 50, heading_deg: 250}
  - {type: arc, radius_m: 8, angle_deg: 82}
  - {type: straight, length_m: 15}
  - {type: waypoints, context: indoor, speed_mps: 1.15, frame_heading_deg: 72,
     points_m: [[0, 30], [6, 30], [6, 34], [6, 30], [0, 30], [0, 62], [-12, 62], [-12, 70], [-12, 62], [0, 62], [0, 80], [25, 80], [25, 40], [32, 40], [25, 40], [25, 10]]}
  - {type: stop, duration_s: 60}
  - {type: waypoints, frame_heading_deg: 72, points_m: [[25, 0], [10, 0], [10, 12], [16, 12], [10, 12], [10, 0], [0, 0], [0, 20]]}
  - {type: stairs, steps: 18, direction: up, heading_deg: 342}
  - {type: waypoints, frame_heading_deg: 72, speed_mps: 1.0,
     points_m: [[-8, 0], [-8, 40], [4, 40], [4, 44], [4, 40], [-8, 40], [-8, 75], [20, 75], [20, 70], [20, 75], [-8, 75], [-8, 50]]}
  - {type: stop, duration_s: 8}
  - {type: waypoints, frame_heading_deg: 72, points_m: [[-8, 10], [-8, 2]]}
  - {type: stairs, steps: 18, direction: down, heading_deg: 162}
  - {type: waypoints, frame_heading_deg: 72, points_m: [[0, -10], [0, -25], [-30, -25]]}
  - {type: straight, length_m: 50, heading_deg: 252, context: outdoor}
  - {type: arc, radius_m: 15, angle_deg: 100}
  - {type: straight, length_m: 60}
anomalies:
  # Structural steel and floor rebar as in building-wings.yaml (justified there from the LORD
  # indoor walks).
  - {type: dipole_field, name: structural steel, context: indoor, footprint: steps, margin_m: 4,
     density_per_m2: 0.15, moment_sigma_Am2: 4, z_min_m: -0.5, z_max_m: 3.0, seed: 17}
  - {type: dipole_field, name: floor rebar, context: indoor, footprint: steps, margin_m: 1.5,
     density_per_m2: 20, moment_sigma_Am2: 0.35, z_min_m: -0.30, z_max_m: -0.10,
     min_distance_m: 0.05, seed: 18}
