# pdrnav reference configuration: EVERY key, its meaning, unit and default.
# Copy the keys you want to change into your own file; absent keys take the default shown.
# Unknown keys and out-of-range values stop the run with FILE:LINE: key.path: what.
# Units are in the key names; angles are in degrees here and SI (radians) inside.
version: 1                       # schema version; only 1 exists

input:
  sensor: ""                     # sensor profile name (config/sensors/NAME.yaml) or path; "" = canonical CSV.
                                 # --sensor on the command line overrides it.
  skip_bad_rows: false           # true: malformed rows are skipped and counted instead of stopping the run

pdr:
  alignment:                     # coarse alignment (roll, pitch) on the first stance; "still" = the detector's base test
    duration_s: 0.4              # a rest this long aligns at once, s
    min_stance_s: 0.1            # else the first still period this long aligns when it ends (a walk that starts in motion), s
    max_accel_deviation_mps2: 0.6   # | |mean f| - g | above this: not a foot on the ground, wait for the next, m/s^2
    initial_heading_deg: 0       # compass heading (clockwise from north) given to body x at the start

  timing:                        # irregular timestamps (see docs/formats.md)
    max_gap_s: 0.02              # forward steps longer than this are counted as gaps and resynchronise the clock
    max_step_s: 0.05             # the longest step ever integrated at once (after a gap), s
    min_dt_fraction: 0.5         # a repeated timestamp with new data advances by this x the nominal dt
    clock_jump_s: 1.0            # a step back this long is a clock jump: a new segment (the track goes on), not a late row, s
    min_rate_hz: 40              # a log sampled slower is an error: too few samples per stance to detect and use it, Hz
    max_bridge_s: 1.5            # a gap up to this long is bridged with the walker's last stride (0: never), s
    bridge_heading_sigma_deg_s: 5  # heading sigma a bridged gap adds per second: the walker may have turned otherwise

  detector:                      # zero-velocity (stance) detector: SHOE/GLRT with an adaptive threshold
    window_s: 0.025              # SHOE window, s (odd number of samples, at least 3)
    sigma_accel_mps2: 0.01       # SHOE accelerometer normalisation, m/s^2
    sigma_gyro_deg_s: 0.1        # SHOE gyro normalisation, deg/s
    threshold: 2.0e5             # base gamma: the threshold never drops below this (plain SHOE at slow pace)
    adaptive: true               # raise gamma with the recent gait (causal): one config for every pace
    adaptive_max_threshold: 1.0e9   # the adaptive gamma never exceeds this
    adaptive_fraction: 0.3       # gamma = valley + fraction x (peak - valley) of log10 T
    adaptive_horizon_s: 1.0      # memory of the valley and peak, s (about one gait cycle)
    min_stance_s: 0.03           # still periods shorter than this make no footfall, s
    velocity_gate_chi2: 16.0     # a new stance needs v^T (P_vv + R)^-1 v <= this (0 = off); rejects mid-swing coasting
    velocity_gate_max_s: 3.0     # ... until no footfall has been accepted this long: then the INS has lost its velocity (a clipped or aliased swing) and the gate yields (0 = never), s
    stance_motion_window_s: 0.5  # a stance this long must show a still foot: over the last window ... (0 = off), s
    stance_max_velocity_mps: 0.2 # ... the velocity its updates took out stays below this (a rolling foot's), else it is a slow motion: the stance ends, those updates are taken back, m/s

  filter:                        # 16-state error-state EKF [position, velocity, attitude, accel bias, gyro bias, rolling height]
    gravity_mps2: 9.80665        # local gravity; 0 = the |f| measured during alignment
    accel_noise_mps2: 0.08       # accelerometer white noise (inflated over the datasheet), m/s^2
    gyro_noise_deg_s: 0.5        # gyro white noise (inflated), deg/s
    accel_bias_walk_mps2_sqrt_s: 1.0e-4   # accelerometer bias random walk, m/s^2/sqrt(s)
    gyro_bias_walk_deg_s_sqrt_s: 5.7296e-4  # gyro bias random walk, deg/s/sqrt(s) (1e-5 rad/s/sqrt(s))
    zupt_noise_mps: 0.01         # stance (rolling-contact) measurement noise, m/s
    # The stance measurement: the foot rolls over its sole, so the sensor moves at h x (w_y, -w_x, 0)
    # (world rate), h = the sensor's height above the rolling contact, estimated by the filter.
    rolling_height_m: 0.05       # initial h, m (foot-mounted sensors sit 0.02-0.15 m above the sole)
    rolling_height_sigma_m: 0.05 # its initial 1-sigma, m (0: h fixed at rolling_height_m)
    rolling_height_walk_m_sqrt_s: 1.0e-4  # its random walk, m/sqrt(s) (the mount may settle)
    zupt_lever_arm_m: 0.15       # what the model leaves out grows the noise by this x |gyro| (m/s per rad/s), m
    zaru: true                   # zero yaw-rate update in rests (the vertical gyro bias; tilt creep is the ZUPT's)
    zaru_min_stance_s: 1.5       # ZARU only in rests: the one the walk starts with and stances at least this long, s
                                 # (a walking stance wobbles at 0.01-0.05 rad/s, which a ZARU would learn as bias)
    zaru_block_s: 0.1            # one ZARU per block of a rest (its mean rate): creep is correlated, s
    zaru_noise_deg_s: 0.05       # a block's 1-sigma floor (how fast a resting foot may creep about the vertical; more if the block is noisier), deg/s
    saturated_rate_sigma_deg_s: 573   # spread of the rate a clipped gyro hides (10 rad/s), deg/s;
                                      # the clip level comes from the sensor profile's gyro_range_deg_s
    initial_tilt_sigma_deg: 1.0  # initial roll/pitch uncertainty, deg
    initial_heading_sigma_deg: 0.1   # initial heading uncertainty (relative heading), deg
    initial_accel_bias_sigma_mps2: 0.05  # initial accelerometer bias uncertainty, m/s^2
    initial_gyro_bias_sigma_deg_s: 0.1   # gyro bias prior (it starts at 0; a calibrated MEMS IMU's turn-on bias), deg/s;
                                         # a sensor profile's gyro_bias_deg_s replaces it

# Where and when (optional): the site's IGRF-14 field is offered to every heading aid
# (declination for true headings; field strength and dip as the disturbance reference).
# `pdrnav run --site LAT,LON,ALT_M,DATE` overrides it. Commented out: no site by default.
#
# site:
#   lat_deg: 32.9645             # WGS84 latitude, deg (required in a site)
#   lon_deg: -116.5785           # longitude, deg east (required)
#   alt_m: 1500                  # height above the ellipsoid, m (default 0)
#   date: 2025-10-01             # YYYY-MM-DD (required)

# The start point on the Earth (optional): the track's ENU origin, so every footfall also gets
# lat_deg,lon_deg,alt_m columns (for `pdrnav export` to KML, GeoJSON, GPX). Never taken from
# the site, which is for the magnetic model and may be kilometres away. `pdrnav run --origin
# LAT,LON[,ALT_M]` overrides it. Commented out: no origin by default.
#
# origin:
#   lat_deg: 46.5191             # WGS84 latitude of the start, deg (required in an origin)
#   lon_deg: 6.5668              # longitude, deg east, [-180, 180] (required)
#   alt_m: 380                   # height above the ellipsoid, m (default 0; give it above sea level
#                                # if the exports' heights should be: the two differ by centimetres over a walk)

# Heading aiding (plugins). Commented out here so this file stays a PDR-only config; see
# config/outdoor-trail.yaml (the magnetometer module, every param in docs/magnetometer.md) and
# config/examples/context-switch.yaml for working ones, and docs/plugin-guide.md.
#
# aiding:
#   plugin_path: [plugins/lib]   # extra plugin folders (relative to this file), searched before
#                                # $PDRNAV_PLUGIN_PATH, <exe>/../lib/pdrnav/plugins, the build tree
#                                # and the installed lib/pdrnav/plugins
#   instances:                   # instance name -> definition; all are created at start-up
#     mag:
#       type: magnetometer       # plugin name: library pdrnav_<type, - as _>.so on the search path
#       library: ""              # or an explicit .so path instead of the type lookup
#       optional: false          # true: if it fails to load or create, warn and run without it
#       isolation: in-process    # process: the plugin runs in a child process of its own, so a
#                                # crash, exit() or hang disables only this instance (with a
#                                # warning) and its printf never reaches the track. Default:
#                                # in-process for pdrnav's own plugins (magnetometer, null,
#                                # fixed-offset found by type in pdrnav's plugin directories),
#                                # process for every other library (docs/plugin-guide.md)
#       timeout_ms: 2000         # isolated only: a call (create, seed, on_footfall) unanswered
#                                # this long kills the child and disables the instance
#       params: {}               # the instance's own parameters (the plugin documents them;
#                                # keys the plugin does not read are errors)
#
# contexts:
#   initial: unknown             # context at the start: outdoor | indoor | tunnel | unknown | any name below
#   active:                      # context -> instances applied there, in priority order (the first
#     outdoor: [mag]             # that speaks wins). Without this map every instance is active
#     tunnel: [mag]              # in every context.
#     indoor: []
#   hysteresis_s: 5.0            # an automatic context proposal must persist this long, s
#   min_dwell_s: 10.0            # no automatic switch within this time of the last one, s
#                                # (commands, e.g. --context 0:outdoor,600:indoor, apply at once
#                                # and override the classifier until the command `auto`)
#   min_confidence: 0.5          # a proposal less sure than this is no opinion
#   classifier:                  # the automatic context classifier (docs/contexts.md)
#     type: environment          # a classifier plugin's type, or library: path/to/x.so
#     optional: false            # true: a load failure is a warning, the run goes on without it
#     isolation: in-process      # as an aid's: process runs it in a child process of its own, so
#                                # a crash, exit() or hang only disables it (one warning; the
#                                # context then changes only on command) and the run goes on.
#                                # Default: in-process for the built-in `environment` found by
#                                # type, process for any other classifier (plugin_path,
#                                # $PDRNAV_PLUGIN_PATH, an explicit library)
#     timeout_ms: 2000           # isolated only: a classify unanswered this long kills it
#     params:                    # the built-in `environment` classifier's (defaults shown):
#       magnetometer: ""         #   instance to read ("": the first of type magnetometer)
#       clean_field_pct: 4.0     #   |field - IGRF| / IGRF at or below: a clean stride, %
#       clean_dip_deg: 2.0       #   |dip - IGRF dip| at or below: a clean stride, deg
#       clean_strides: 20        #   window for outdoor (out of unknown: disturbed_strides)
#       clean_fraction: 0.9      #   of it clean: outdoor
#       exit_clean_run: 12       #   or, leaving indoor / tunnel, this many clean strides in a row
#       disturbed_strides: 10    #   window for indoor / tunnel
#       disturbed_fraction: 0.5  #   of it disturbed: indoor or tunnel, by the path:
#       straight_path_m: 50      #   a tunnel is this much path turning at most
#       straight_path_indoor_m: 100  # (this much when indoors already)
#       max_path_turn_deg: 20    #   this much; more is a building's corner
#       min_stride_m: 0.2        #   shorter strides carry no direction
#       unknown_strides: 10      #   strides in a row without a field reference: unknown

# live: what `pdrnav live` needs beyond a run (docs/live.md); a run ignores it.
# live:
#   status_period_s: 1.0         # WalkerStatus published this often, s
#   silent_after_s: 3.0          # a walker without samples for this long is silent, s
#   walkers:                     # created at start (plugins loaded before the network starts);
#     - name: red                # others are created when their first batch arrives
#       sensor: lord-3dm-gx5-25  # its unit's profile (ranges, mount yaw); "" = input.sensor
#   map_overlay:                 # the browser console's background image (docs/console.md);
#     image: site-plan.png       # PNG/JPEG/GIF/WebP/SVG, relative to this file; needs origin:
#     south_west: [lat_deg, lon_deg]   # the image's corners (north up, not rotated)
#     north_east: [lat_deg, lon_deg]
