# Scenario "hospital": an outdoor approach with a calibration circle, ~13 min in a hospital
# whose 180-m corridors run at 48 deg to north, with wards off them, a 45-s wait, then out
# and on. Catches a heading aid that waits for a second corridor direction while the first
# corridor drifts (found in stop 25: 6.5 deg by its end), or a classifier that calls a long
# corridor a tunnel (it did after 100 m until stop 25, docs/contexts.md).
# Building frame of the waypoints: +y along 48 deg, origin where each waypoints segment starts.
# Schema: see short.yaml's header and docs/simulator.md.
name: hospital
seed: 1
site: {lat_deg: 51.5, lon_deg: -0.12, alt_m: 20, date: 2026-05-01}
start_heading_deg: 138
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 21}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: right, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 3}
  - {type: straight, length_m: 30, heading_deg: 138}
  - {type: waypoints, context: indoor, speed_mps: 1.3, frame_heading_deg: 48,
     points_m: [[0, 10], [0, 190], [8, 190], [8, 200], [8, 190], [0, 190], [-40, 190], [-40, 20], [-48, 20], [-40, 20], [-40, 5]]}
  - {type: stop, duration_s: 45}
  - {type: waypoints, frame_heading_deg: 48, points_m: [[0, 150], [20, 150], [20, 0], [40, 0]]}
  - {type: straight, length_m: 40, heading_deg: 138, context: outdoor}
  - {type: straight, length_m: 60, heading_deg: 48}
anomalies:
  # Structural steel and floor rebar as in building-wings.yaml (justified there from the LORD
  # indoor walks).
  - {type: dipole_field, name: structural steel, context: indoor, footprint: steps, margin_m: 4,
     density_per_m2: 0.15, moment_sigma_Am2: 4, z_min_m: -0.5, z_max_m: 3.0, seed: 37}
  - {type: dipole_field, name: floor rebar, context: indoor, footprint: steps, margin_m: 1.5,
     density_per_m2: 20, moment_sigma_Am2: 0.35, z_min_m: -0.30, z_max_m: -0.10,
     min_distance_m: 0.05, seed: 38}
