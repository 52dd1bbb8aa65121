# Scenario "building-wings": an outdoor approach with a calibration circle, ~7 min in a
# concrete-and-steel building whose main wing runs at 20 deg to north, with wings at 45 deg
# to it (corridors at 65 and 335 deg), a round atrium walked on a 10-m arc, stairs to the
# first floor (a gallery and a 45-deg wing there) and back, then out and on. Catches a
# heading aid that assumes one right-angled corridor grid, or trusts the indoor field.
# Building frame of the comments: +y along the main wing (20 deg), +x to 110 deg, origin
# at the entrance.
# Schema: see short.yaml's header and docs/simulator.md.
name: building-wings
seed: 1
site: {lat_deg: 48.1500, lon_deg: 11.5680, alt_m: 520, date: 2025-08-16}
start_heading_deg: 110
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: left, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 3}
  - {type: straight, length_m: 60, heading_deg: 110}
  - {type: straight, length_m: 25, heading_deg: 20}
  # Ground floor: up the main wing, out and back along wing A (65 deg), a diamond through
  # wing B (335 deg, then 65 deg) back onto the main axis at y = 95.4.
  - {type: waypoints, context: indoor, speed_mps: 1.2, frame_heading_deg: 20,
     points_m: [[0, 25], [21.21, 46.21], [0, 25], [0, 60], [-17.68, 77.68], [0, 95.36]]}
  # The atrium: round it clockwise, 270 deg on its 10-m gallery, to its south side.
  - {type: arc, radius_m: 10, angle_deg: 270, heading_deg: 20}
  - {type: stairs, steps: 20, direction: up, heading_deg: 290}
  # First floor: a gallery down the main wing (x = -6), out and back along a 45-deg wing
  # (245 deg), on to y = 12.
  - {type: waypoints, frame_heading_deg: 20,
     points_m: [[-10.4, 0], [-10.4, -45.36], [-31.61, -66.57], [-10.4, -45.36], [-10.4, -73.36], [-0.4, -73.36]]}
  - {type: stop, duration_s: 20}
  - {type: stairs, steps: 20, direction: down, heading_deg: 110}
  # Ground floor again: a 65-deg corridor, a 335-deg one onto wing A, along it back to the
  # main axis and out through the entrance.
  - {type: waypoints, frame_heading_deg: 20,
     points_m: [[21.21, 21.21], [9.91, 32.51], [-9.6, 13.0], [-9.6, -12.0]]}
  - {type: straight, length_m: 40, heading_deg: 200, context: outdoor}
  - {type: arc, radius_m: 20, angle_deg: -90}
  - {type: straight, length_m: 80}
anomalies:
  # Structural steel (columns, beams, ducts, radiators), as in building.yaml, along the
  # floors walked.
  - {type: dipole_field, name: structural steel, context: indoor, footprint: steps, margin_m: 4,
     density_per_m2: 0.15, moment_sigma_Am2: 4, z_min_m: -0.5, z_max_m: 3.0, seed: 7}
  # Floor slab reinforcement, what makes real indoor walks so disturbed: the steel is a few
  # cm under the foot. A mesh of 12-mm bars, ~20 crossings or bar pieces per m^2 (a 22-cm
  # mesh), each piece magnetised to ~0.1-0.5 A m^2 (0.25 m of bar at a few kA/m), 3-23 cm
  # under the surface with the sensor 7 cm above it: z -0.30..-0.10 m from the sensor's
  # stance height, softened at 5 cm. The numbers are fitted to the LORD indoor walks
  # (tests/data/lord-3dm-gx5-25, ../shared/data/README.md): the mean |m| of each stance
  # spreads (p95 - p5) over 0.41-0.69 of its median (walks 31-33, 35, 39; IQR 0.11-0.26),
  # from 17-32 uT to 61-75 uT around medians of 40-50 uT; all samples 0.45-0.84 (31-35, 39,
  # peaks to 97 uT). Here, seed 1: stances 0.59 (IQR 0.21), 14-92 uT around 50 uT; all
  # samples 0.44; outdoors 0.09.
  # At the footfalls the anomaly is 11 uT (median; p90 25 uT), the horizontal field turned
  # 11 deg (p90 37 deg), ||B| - F| / F 11 % (p90 31 %). building.yaml's steel alone gives
  # 0.06 and 0.8 % (p90): as clean as outdoors.
  - {type: dipole_field, name: floor rebar, context: indoor, footprint: steps, margin_m: 1.5,
     density_per_m2: 20, moment_sigma_Am2: 0.35, z_min_m: -0.30, z_max_m: -0.10,
     min_distance_m: 0.05, seed: 8}
  - {type: dipole, name: manhole cover, at_path_m: 45, lateral_m: 0.1, depth_m: 0.25, moment_Am2: [2, -1, 5]}
