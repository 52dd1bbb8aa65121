# Scenario "mall": an outdoor approach with a calibration circle, ~7.5 min in a shopping
# centre whose corridors run at 13 deg to north: a 120-m first corridor (long enough to read
# as a tunnel, and to drift before a second direction is walked), a round promenade (a 30-m
# radius arc through 120 deg), a 25-s stop, the corridors again, then out past the building's
# steel and on. Catches a grid learned from a long leg's drifted middle, and a curve's pieces
# taken for off-grid corridors (both found by this scenario in stop 25, docs/hde.md).
# Building frame of the waypoints: +y along 13 deg, origin where each waypoints segment starts.
# Schema: see short.yaml's header and docs/simulator.md.
name: mall
seed: 1
site: {lat_deg: -33.87, lon_deg: 151.21, alt_m: 20, date: 2026-09-01}
start_heading_deg: 103
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 13}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: left, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 3}
  - {type: straight, length_m: 40, heading_deg: 103}
  - {type: waypoints, context: indoor, speed_mps: 1.2, frame_heading_deg: 13,
     points_m: [[0, 120], [30, 120], [30, 60], [-20, 60]]}
  - {type: arc, radius_m: 30, angle_deg: 120}
  - {type: straight, length_m: 40}
  - {type: stop, duration_s: 25}
  - {type: waypoints, frame_heading_deg: 13, points_m: [[0, -10], [0, -60], [40, -60], [40, -20], [10, -20]]}
  - {type: straight, length_m: 40, heading_deg: 283, context: outdoor}
  - {type: arc, radius_m: 15, angle_deg: -90}
  - {type: straight, length_m: 60}
anomalies:
  # Structural steel and floor rebar as in building-wings.yaml (justified there from the LORD
  # indoor walks).
  - {type: dipole_field, name: structural steel, context: indoor, footprint: steps, margin_m: 4,
     density_per_m2: 0.15, moment_sigma_Am2: 4, z_min_m: -0.5, z_max_m: 3.0, seed: 27}
  - {type: dipole_field, name: floor rebar, context: indoor, footprint: steps, margin_m: 1.5,
     density_per_m2: 20, moment_sigma_Am2: 0.35, z_min_m: -0.30, z_max_m: -0.10,
     min_distance_m: 0.05, seed: 28}
