#!/usr/bin/env bash
# PDR-only baseline on simulated scenarios (docs/baseline.md): simulate each scenario with a
# few seeds, run config/pdr-only.yaml, score against the truth with --align 5 (the PDR core
# has no absolute heading). Prints one Markdown table row per run.
#   bash tools/baseline.sh [SCENARIO ...]       (default: short trail; seeds from $SEEDS or "1 2 3")
set -euo pipefail
cd "$(dirname "$0")/.."
pdrnav=${PDRNAV:-build/bin/pdrnav}
config=${CONFIG:-config/pdr-only.yaml}
seeds=${SEEDS:-1 2 3}
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(short trail)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| scenario | seed | distance | mean | max | final | heading RMS | heading max | stride ratio | similarity scale |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for sc in "${scenarios[@]}"; do
  for seed in $seeds; do
    dir="$work/$sc-$seed"
    "$pdrnav" simulate --scenario "config/scenarios/$sc.yaml" --output "$dir" --seed "$seed" --json > /dev/null
    "$pdrnav" run --config "$config" --input "$dir/imu.csv" --output "$dir/track.csv" --no-progress --json > /dev/null
    "$pdrnav" evaluate --truth "$dir" "$dir/track.csv" --align 5 --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
print("| %s | %s | %.0f m | %.2f %% (%.1f m) | %.2f %% (%.1f m) | %.2f %% | %.1f deg | %.1f deg | %.4f | %.4f |" % (
    sys.argv[1], sys.argv[2], d["distance_m"], d["mean_pct"], d["mean_m"], d["max_pct"], d["max_m"],
    d["final_pct"], d["heading_rms_deg"], d["heading_max_deg"], d["stride_ratio"], d["similarity_scale"]))' "$sc" "$seed"
  done
done
