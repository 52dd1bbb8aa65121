# PDR core only: zero-velocity-aided inertial navigation, no heading aiding.
# Heading is relative to the start (initial heading 0 = body x pointing "north").
# Every key and its default is documented in config/reference.yaml; this file keeps the
# defaults, which are tuned to work unchanged on every bundled walk at every pace.
version: 1
pdr:
  alignment:
    initial_heading_deg: 0
