#!/usr/bin/env bash
# Magnetometer module on the simulated 3.2-km trail, warm and cold start (docs/accuracy.md).
# Warm: each walk starts from the calibration a previous walk (seed 100, the same boot
# sensor) saved, as in the field. Cold: no saved calibration. PDR-only: aligned 5 m out.
# Prints one Markdown table row per seed.
#   bash tools/trail-warm-cold.sh            (seeds from $SEEDS or "1 2 3")
set -euo pipefail
cd "$(dirname "$0")/.."
pdrnav=${PDRNAV:-build/bin/pdrnav}
seeds=${SEEDS:-1 2 3}
site=32.9645,-116.5785,1500,2025-10-01   # config/scenarios/trail.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp config/outdoor-trail.yaml "$work/"   # its calibration file lives next to it
run() {  # run SIM TAG -> evaluation JSON on stdout
  "$pdrnav" run --config "$work/outdoor-trail.yaml" --input "$1/imu.csv" --output "$1/$2.csv" \
    --site="$site" --no-progress --json > /dev/null
  "$pdrnav" evaluate --truth "$1" "$1/$2.csv" --json
}
"$pdrnav" simulate --scenario config/scenarios/trail.yaml --output "$work/previous" --seed 100 --json > /dev/null
run "$work/previous" mag > /dev/null 2>&1   # starts uncalibrated, calibrates at its circle
cp "$work/mag-calibration.yaml" "$work/saved.yaml"
echo "| seed | warm mean | warm max | cold mean | cold max | PDR-only mean | PDR-only max |"
echo "|---|---|---|---|---|---|---|"
for seed in $seeds; do
  sim="$work/trail-$seed"
  "$pdrnav" simulate --scenario config/scenarios/trail.yaml --output "$sim" --seed "$seed" --json > /dev/null
  cp "$work/saved.yaml" "$work/mag-calibration.yaml"
  run "$sim" warm > "$sim/warm.json"
  rm -f "$work/mag-calibration.yaml"
  run "$sim" cold > "$sim/cold.json" 2> /dev/null   # warns that there is no calibration: expected
  "$pdrnav" run --config config/pdr-only.yaml --input "$sim/imu.csv" --output "$sim/pdr.csv" --no-progress --json > /dev/null
  "$pdrnav" evaluate --truth "$sim" "$sim/pdr.csv" --align 5 --json > "$sim/pdr.json"
  python3 - "$seed" "$sim" <<'EOF'
import json, sys
seed, sim = sys.argv[1], sys.argv[2]
w, c, p = (json.load(open(f"{sim}/{k}.json")) for k in ("warm", "cold", "pdr"))
print("| %s | %.3f %% | %.3f %% | %.3f %% | %.3f %% | %.2f %% | %.2f %% |" % (
    seed, w["mean_pct"], w["max_pct"], c["mean_pct"], c["max_pct"], p["mean_pct"], p["max_pct"]))
EOF
  rm -rf "$sim"
done
