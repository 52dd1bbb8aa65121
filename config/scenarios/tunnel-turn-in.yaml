# Scenario "tunnel-turn-in": the tunnel scenario (tunnel.yaml) entered round a corner: the
# approach runs south (170 deg) and turns left by 90 deg (8-m radius) 15 m before the portal, as
# a path turning into a mine adit or a service tunnel does. Disturbed, with a corner in the
# last 50 m, the first straight reads as a building's corridor (docs/contexts.md), and the
# heading's last clean fix is only 15 m before the portal (docs/hde.md, stop 31).
# Schema: see short.yaml's header and docs/simulator.md.
name: tunnel-turn-in
seed: 1
site: {lat_deg: 47.3769, lon_deg: 8.5417, alt_m: 420, date: 2025-08-16}
start_heading_deg: 80
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 3, turns: 2, direction: right, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 5}
  - {type: straight, length_m: 50, heading_deg: 170}
  - {type: arc, radius_m: 8, angle_deg: -90}
  - {type: straight, length_m: 15, heading_deg: 80}
  - {type: straight, length_m: 300, climb_m: 4, context: tunnel}
  - {type: arc, radius_m: 400, angle_deg: 25, climb_m: 2}
  - {type: straight, length_m: 250, climb_m: 3}
  - {type: stop, duration_s: 30}
  - {type: arc, radius_m: 600, angle_deg: -20, climb_m: 2}
  - {type: straight, length_m: 250, speed_mps: 1.6}
  - {type: arc, radius_m: 300, angle_deg: 15}
  - {type: straight, length_m: 40, context: outdoor}
anomalies:
  - {type: rail, name: rails and traction return, context: tunnel, lateral_m: 1.8, height_m: -0.3,
     amplitude_uT: 6, wavelength_m: 35, decay_m: 2.0, current_A: 20, seed: 3}
