# In tunnels (rail and road tunnels, long galleries): the PDR core plus heuristic drift
# elimination in straight-path mode (docs/hde.md; Borenstein, Ojeda & Kwanmuang's HDR). A
# tunnel has no grid, but it runs straight for hundreds of metres: while it does, the
# walked direction must not change, so whatever the heading gains there is gyro drift:
#  - a stretch starts on four straight strides; each stride is measured only once the
#    stretch has gone on straight for curvature_window_m after it, so a bend (a 300-m radius
#    turns 0.19 deg per metre) is found before its strides could flatten it;
#  - on a bend the stretch ends and nothing is measured, but the learned drift rate keeps
#    correcting the heading through it; a new stretch starts after it;
#  - the drift rate is the residual vertical-gyro bias: learned on the straights, it carries
#    the PDR's own re-estimates at stops (the zero angular rate update).
# Headings stay relative to the start (nothing here knows north). PDR core: the defaults of
# config/pdr-only.yaml. Every key, its unit, default and reason: docs/hde.md.
#   pdrnav run --config config/tunnel-hde.yaml --input imu.csv --output track.csv
version: 1
pdr:
  alignment:
    initial_heading_deg: 0
aiding:
  instances:
    tunnel:
      type: hde
      params:
        mode: straight-path
        curvature_window_m: 90      # strides confirmed straight over this distance after them (resolves a 1600-m bend)
        stride_sigma_deg: 2         # one stride's walked direction, 1 sigma
        drift_prior_deg_h: 80       # residual vertical-gyro drift after the start rest
        drift_walk_deg_h_sqrt_s: 4.6   # its wander: 80 deg/h bias instability, ~10-min correlation
contexts:
  initial: tunnel
  active: {indoor: [tunnel], outdoor: [tunnel], tunnel: [tunnel], unknown: [tunnel]}
