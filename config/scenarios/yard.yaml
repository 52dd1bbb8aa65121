# Scenario "yard": the magnetometer calibrated in a small space, as at a staging area: two
# tight circles (1.5 m radius, about 12 footfalls each) before the walk. A circle this tight
# leaves 30-45 deg between footfall headings; the calibration needs the stance readings at
# full rate to close the gaps (issue 9). Same site and boot sensor as "trail".
# Schema: see config/scenarios/short.yaml and docs/simulator.md.
name: yard
seed: 1
site: {lat_deg: 32.9645, lon_deg: -116.5785, alt_m: 1500, date: 2025-10-01}
start_heading_deg: 20
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 1.5, turns: 1, direction: left, speed_mps: 1.0, context: outdoor}
  - {type: circle, radius_m: 1.5, turns: 1, direction: left, speed_mps: 1.0}
  - {type: straight, length_m: 100, heading_deg: 20}
  - {type: arc, radius_m: 30, angle_deg: 90}
  - {type: straight, length_m: 100}
