# Context switching between heading-aiding instances, with the built-in test plugins:
#   pdrnav run --config config/examples/context-switch.yaml --sensor lord-3dm-gx5-25 \
#     --input tests/data/lord-3dm-gx5-25/SensorConnectData_32.csv.gz --output track.csv \
#     --context 0:outdoor,25:indoor,45:tunnel,60:outdoor
# The "null" aid says nothing, so the PDR heading stands (and a held correction stays);
# the fixed-offset aids apply a constant correction. Every instance sees every footfall;
# only the active context's instances are applied.
version: 1
aiding:
  instances:
    quiet:
      type: "null"              # quoted: a bare null is YAML's null
    plus5:
      type: fixed-offset
      params: {offset_deg: 5.0, sigma_deg: 2.0}
    minus3:
      type: fixed-offset
      params: {offset_deg: -3.0, sigma_deg: 2.0}
contexts:
  initial: outdoor
  active:                       # context -> instances in priority order
    outdoor: [quiet]
    indoor: [plus5]
    tunnel: [minus3]
    unknown: []
  hysteresis_s: 5               # for automatic context sources
  min_dwell_s: 10
