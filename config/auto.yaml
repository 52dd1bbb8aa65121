# One deployment for every environment (docs/contexts.md): the PDR core, the magnetometer
# module outdoors, HDE in buildings, HDE's straight-path mode in tunnels, and the built-in
# classifier that tells the three apart by itself:
#  - outdoor (the field's strength and dip match the site's IGRF-14 value): magnetometer;
#  - indoor (the field disturbed, the path has corners): HDE on the building's grid;
#  - tunnel (the field disturbed, one long straight path): HDE holding the walked direction of
#    each straight stretch, leaving bends alone, and measuring the magnetometer's heading, however
#    disturbed, against the offset it learns at the portal (docs/hde.md): that carries the
#    heading through the bends;
#  - unknown (no magnetometer, no site, or not calibrated yet: nothing to tell from): the
#    magnetometer if it has a heading, else HDE.
# At every switch the incoming module is seeded with the fused heading: the track does not
# jump. An operator's command (`pdrnav run --context 0:indoor,...`) overrides the classifier
# until the command `auto`. Give the site (IGRF-14: declination, reference field) here or with
# --site, and walk one full circle in a clear spot at the start (the magnetometer's
# calibration, kept in calibration_file for the next walk). Every key: config/reference.yaml.
#   pdrnav run --config config/auto.yaml --input imu.csv --output track.csv \
#     --site 32.9645,-116.5785,1500,2025-10-01
version: 1
pdr:
  alignment:
    initial_heading_deg: 0        # until the magnetometer speaks; its first heading replaces it
# site:
#   {lat_deg: 32.9645, lon_deg: -116.5785, alt_m: 1500, date: 2025-10-01}
aiding:
  instances:
    mag:
      type: magnetometer
      params:
        calibration_file: mag-calibration.yaml   # relative to this file's directory
        background_calibration: true
        levelling_offset: true        # remove the tilt an unlearnt accel bias gives, measured at each full turn
        calibration:
          min_points: 12              # footfalls in the turn (one reading per footfall)
          max_azimuth_gap_deg: 45     # a full 360 deg, in strides of up to 45 deg
          max_residual_rms_uT: 1.0
          max_outlier_fraction: 0.35
          max_radius_deviation_fraction: 0.15   # against IGRF's horizontal field
          turn_deg: 340               # net PDR turn that counts as a full circle (the gates check coverage)
          max_turn_duration_s: 120
          straight_footfalls: 8       # this many footfalls in a row, each turning less than
          straight_turn_deg: 5        # this: a straight, which ends the turn in progress
        disturbance:
          field_threshold_pct: 4      # |F - F_ref| / F_ref
          dip_threshold_deg: 2
          turn_rate_threshold_deg_s: 3
          hold_measurements: 1        # the flag stays up this many readings more
          heading_consistency_deg: 3  # against the gyro-propagated heading
          relock_measurements: 5      # steadily off it, all else clean: the gyros drifted
        filter:
          mag_heading_sigma_deg: 1.5  # R of Eq. 20
          heading_process_noise_deg2_s: 4.9e-3   # gyro ARW^2 (nIMU 4.2 deg/sqrt(h))
          bias_prior_sigma_deg_s: 0.022          # nIMU bias drift 80 deg/h
          bias_random_walk_deg_s_sqrt_s: 1.0e-4
          turn_noise_pct: 1                      # a turn costs ~1 % of its angle (as HDE's)
    hde:                            # buildings: corridors every 90 deg (docs/hde.md)
      type: hde
      params:
        mode: grid
    hde_path:                       # tunnels: the walked direction of each straight stretch
      type: hde
      params:
        mode: straight-path
        magnetometer: mag             # its heading, disturbed, as a relative measure through bends
        drift_from: hde               # a corridor's drift comes with the heading at the handover
contexts:
  initial: unknown
  active:
    outdoor: [mag]
    indoor: [hde]
    tunnel: [hde_path]
    unknown: [mag, hde]
  hysteresis_s: 5
  min_dwell_s: 10
  min_confidence: 0.5
  classifier:
    type: environment               # rules and parameters: docs/contexts.md
