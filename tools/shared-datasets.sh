#!/usr/bin/env bash
# Every shared dataset (../shared/data, or $DATA) through config/pdr-only.yaml and
# config/auto.yaml, one configuration each: LORD walks 31-35, 39, 42, 43 scored against their
# ground-control points (mean/max % of distance, stride-length ratio), the x-io loops and the
# OpenShoe figure-eight end to start, with the mount yaw each run estimated. The figures every
# closing note reports (all datasets, not the ones that pass).
#   bash tools/shared-datasets.sh            (PDRNAV=build/bin/pdrnav by default)
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,7p' "$0"; exit 0 ;; esac
cd "$(dirname "$0")/.."
P=${PDRNAV:-build/bin/pdrnav}
D=${DATA:-../shared/data}
[ -x "$P" ] || { echo "shared-datasets: $P: not built (bash tools/setup.sh build)" >&2; exit 1; }
[ -d "$D/lord-3dm-gx5-25" ] || { echo "shared-datasets: $D: no shared data here" >&2; exit 1; }
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
for cfg in pdr-only auto; do
  cp config/$cfg.yaml $W/$cfg.yaml
  for n in 31 32 33 34 35 39 42 43; do
    s=lord-3dm-gx5-25; [ $n = 42 -o $n = 43 ] && s=lord-3dm-gx5-25-compensated
    rm -f $W/mag-calibration.yaml
    $P run --config $W/$cfg.yaml --sensor $s --input $D/lord-3dm-gx5-25/SensorConnectData_$n.csv --output $W/t.csv --no-progress --json > $W/r.json 2>$W/err || { cat $W/err >&2; exit 1; }
    $P evaluate $W/t.csv --gcp $D/lord-3dm-gx5-25/SensorConnectData_${n}_GCP.csv --json | python3 -c '
import json,sys; d=json.load(sys.stdin); r=json.load(open(sys.argv[3]))
print("%-8s walk %s: mean %.3f %% max %.2f %% stride ratio %.4f mount yaw %.1f" % (sys.argv[1], sys.argv[2], d["mean_pct"], d["max_pct"], d["stride_ratio"], r["mount_yaw_deg"]))' $cfg $n $W/r.json
  done
  for f in short_walk long_walk; do
    rm -f $W/mag-calibration.yaml
    $P run --config $W/$cfg.yaml --sensor xio-ngimu --input $D/xio-ngimu/$f.csv --output $W/t.csv --no-progress --json > $W/r.json 2>$W/err || { cat $W/err >&2; exit 1; }
    $P evaluate $W/t.csv --loop --json | python3 -c '
import json,sys; d=json.load(sys.stdin); r=json.load(open(sys.argv[3]))
print("%-8s x-io %s: end-to-start %.3f %% of %.1f m, mount yaw %.1f" % (sys.argv[1], sys.argv[2], d["end_to_start_pct"], d["distance_m"], r["mount_yaw_deg"]))' $cfg $f $W/r.json
  done
  rm -f $W/mag-calibration.yaml
  $P run --config $W/$cfg.yaml --sensor openshoe --input $D/openshoe-820hz/OpenShoeDataSet.txt --output $W/t.csv --no-progress --json > $W/r.json 2>$W/err || { cat $W/err >&2; exit 1; }
  $P evaluate $W/t.csv --loop --json | python3 -c '
import json,sys; d=json.load(sys.stdin); r=json.load(open(sys.argv[2]))
print("%-8s OpenShoe: end-to-start %.3f %% of %.1f m (%.2f m), mount yaw %.1f" % (sys.argv[1], d["end_to_start_pct"], d["distance_m"], d["end_to_start_m"], r["mount_yaw_deg"]))' $cfg $W/r.json
done
