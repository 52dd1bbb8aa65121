# Scenario "tunnel-long-approach": the tunnel scenario (tunnel.yaml) reached by 300 m of
# straight road instead of 60 m: the straight run that HDE's straight-path mode carries into
# the tunnel from the magnetometer's last clean fix is four minutes long at the portal
# (docs/hde.md, stop 31).
# Schema: see short.yaml's header and docs/simulator.md.
name: tunnel-long-approach
seed: 1
site: {lat_deg: 47.3769, lon_deg: 8.5417, alt_m: 420, date: 2025-08-16}
start_heading_deg: 80
# The same boot sensor on every walk: a calibration saved on one walk fits the next.
magnetometer: {sensor_seed: 7}
segments:
  - {type: circle, radius_m: 3, turns: 2, direction: right, speed_mps: 1.0, context: outdoor}
  - {type: stop, duration_s: 5}
  - {type: straight, length_m: 300, heading_deg: 80}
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
