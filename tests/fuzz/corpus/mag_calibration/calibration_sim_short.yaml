# pdrnav magnetometer calibration (docs/formats.md). The checksum covers every value:
# a hand edit makes the file corrupt.
format: pdrnav-magnetometer-calibration
version: 1
made:
  data_t_start_s: 9.865
  data_t_end_s: 313.245
  source: "sim/imu.csv"
  levelled_input: false
misalignment: [[0.999931716655, 6.12066708074e-05, -0.0116858153409], [6.12066708074e-05, 0.999945136598, 0.0104747337384], [0.0116858153409, -0.0104747337384, 0.999876853254]]
hard_iron_uT: [3.31997558216, 32.5746579275]
soft_iron_correction: [[1.00374023049, 0.0235665462134], [0.0235665462134, 0.996827019288]]
vertical_offset_uT: 0
field_radius_uT: 24.1815328286
stats:
  points: 265
  plane_rms_uT: 0.118822023315
  ellipse_rms_uT: 0.124179003513
  plane_sigma_uT: 0.0978732286255
  ellipse_sigma_uT: 0.17791851891
  outlier_fraction: 0.0981132075472
  misalignment_rad: 0.015693901599
  axis_ratio: 1.04878556123
  max_azimuth_gap_rad: 0.459437939932
  in_plane_ratio: 0.875344993614
  solver_iterations: 5
  converged: true
checksum: "566a6be3"
