# Scenario "open-hall": an outdoor approach with a calibration circle, then ~7 min in an
# open exhibition hall (40 m x 60 m, its long walls at 15 deg to north) with a concrete
# floor and a steel roof: legs along the walls, and visitors' crossings from stand to stand
# at odd angles to them (13-38 deg off the walls' axes, none at 0, 45 or 90), with two stops
# at stands; then out and on. Catches a heading aid that snaps walks to the hall's grid.
# Hall frame of the comments: +y along the long walls (15 deg), +x to 105 deg, origin at the
# south-west corner; the door is at (20, 0). Field: as building-wings.yaml.
# Schema: see short.yaml's header and docs/simulator.md.
name: open-hall
seed: 1
site: {lat_deg: 52.3210, lon_deg: 9.8100, alt_m: 60, date: 2025-08-16}
start_heading_deg: 60
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: right, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 3}
  - {type: straight, length_m: 50, heading_deg: 60}
  - {type: straight, length_m: 30, heading_deg: 15}
  # Round the walls 2 m inside them: (20, 2), (2, 2), (2, 58), (38, 58).
  - {type: waypoints, context: indoor, speed_mps: 1.3, frame_heading_deg: 15,
     points_m: [[0, 2], [-18, 2], [-18, 58], [18, 58]]}
  # Crossings to (12, 8), (35, 40), (6, 47): 27.5, 35.7 and 13.6 deg off the walls' axes.
  - {type: waypoints, speed_mps: 1.0, frame_heading_deg: 15, points_m: [[-26, -50], [-3, -18], [-32, -11]]}
  - {type: stop, duration_s: 15}
  # To (25, 12), (38, 22): 28.5 and 37.6 deg.
  - {type: waypoints, speed_mps: 1.0, frame_heading_deg: 15, points_m: [[19, -35], [32, -25]]}
  # Along the east and south walls to (38, 2), (22, 2).
  - {type: waypoints, speed_mps: 1.3, frame_heading_deg: 15, points_m: [[0, -20], [-16, -20]]}
  # To (14, 36), (33, 50): 13.2 and 36.4 deg.
  - {type: waypoints, speed_mps: 1.0, frame_heading_deg: 15, points_m: [[-8, 34], [11, 48]]}
  - {type: stop, duration_s: 15}
  # To (3, 30), (20, 3): 33.7 and 32.2 deg; out through the door.
  - {type: waypoints, speed_mps: 1.0, frame_heading_deg: 15, points_m: [[-30, -20], [-13, -47], [-13, -50]]}
  - {type: straight, length_m: 30, heading_deg: 195, speed_mps: 1.4, context: outdoor}
  - {type: arc, radius_m: 15, angle_deg: 120}
  - {type: straight, length_m: 60}
anomalies:
  # The roof's steel, columns, stands and ducts (building.yaml's field) along the floor walked.
  - {type: dipole_field, name: structural steel, context: indoor, footprint: steps, margin_m: 4,
     density_per_m2: 0.15, moment_sigma_Am2: 4, z_min_m: -0.5, z_max_m: 3.0, seed: 5}
  # Floor slab reinforcement: as building-wings.yaml (the numbers are justified there).
  - {type: dipole_field, name: floor rebar, context: indoor, footprint: steps, margin_m: 1.5,
     density_per_m2: 20, moment_sigma_Am2: 0.35, z_min_m: -0.30, z_max_m: -0.10,
     min_distance_m: 0.05, seed: 6}
