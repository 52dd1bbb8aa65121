# Scenario "tunnel-bend": 1.5 km through a rail tunnel with one gentle bend (radius 300 m,
# 60 deg) between two long straights and a gentle grade; rails beside the walkway as in
# tunnel.yaml (a slowly varying magnetisation and a traction return current). Outdoor
# calibration at the west portal, out into the open at the east portal. Catches a heading
# aid that holds the heading straight through a bend it cannot see, or trusts the rails'
# field.
# Schema: see short.yaml's header and docs/simulator.md.
name: tunnel-bend
seed: 1
site: {lat_deg: 59.9139, lon_deg: 10.7522, alt_m: 30, date: 2025-08-16}
start_heading_deg: 95
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 3, turns: 1, direction: right, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 5}
  - {type: straight, length_m: 60, heading_deg: 95}
  - {type: straight, length_m: 600, climb_m: 5, speed_mps: 1.5, context: tunnel}
  - {type: arc, radius_m: 300, angle_deg: 60, climb_m: 2, speed_mps: 1.5}
  - {type: stop, duration_s: 20}
  - {type: straight, length_m: 600, climb_m: -3, speed_mps: 1.5}
  - {type: straight, length_m: 60, context: outdoor}
anomalies:
  - {type: rail, name: rails and traction return, context: tunnel, lateral_m: 1.8, height_m: -0.3,
     amplitude_uT: 6, wavelength_m: 35, decay_m: 2.0, current_A: 20, seed: 4}
