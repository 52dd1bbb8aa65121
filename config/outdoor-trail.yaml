# Outdoors on a trail (and in tunnels without rails): the PDR core plus the magnetometer
# module (paper sections 2-4). The magnetometer bounds the gyro heading drift:
#  - it starts with the calibration saved on the previous walk (calibration_file) and
#    recalibrates itself whenever the walker turns a full circle in a clear spot; walk one
#    circle (any size, ~3-10 m across) away from cars, fences and pipes at the start;
#  - readings that disagree with the site's field (IGRF-14), its dip or the gyro's rate of
#    turn are flagged and skipped: the heading then runs on the gyros alone;
#  - headings are true north: give the site here or with `pdrnav run --site LAT,LON,ALT_M,DATE`.
# Every key, its unit and its default: config/reference.yaml.
#   pdrnav run --config config/outdoor-trail.yaml --input imu.csv --output track.csv \
#     --site 32.9645,-116.5785,1500,2025-10-01
version: 1
pdr:
  alignment:
    initial_heading_deg: 0        # until the magnetometer speaks; its first heading replaces it
# site:                           # where and when: IGRF-14 declination, field strength and dip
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
