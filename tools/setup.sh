#!/usr/bin/env bash
# One-stop set-up for a fresh Debian 12 machine (run as root; only Debian's archive needed):
#   bash tools/setup.sh demo   install what is missing, build (Release), run a bundled real walk
#   bash tools/setup.sh test   install what is missing, build (Release), run the whole test suite
# Safe to re-run: packages already installed are skipped and the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-demo}
case "$mode" in demo|test|build) ;; *) echo "usage: bash tools/setup.sh demo|test|build" >&2; exit 2 ;; esac

# Debian 12 packages (see docs/dependencies.md for what each is for).
packages=(cmake g++ make pkg-config libeigen3-dev libceres-dev libfastrtps-dev libfastcdr-dev
  fastddsgen fastdds-tools default-jre-headless libyaml-cpp-dev libgeographiclib-dev libcli11-dev
  libspdlog-dev libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages (${missing[*]}); run as root or install them first" >&2
    exit 1
  fi
  echo "setup: installing ${#missing[@]} Debian packages..."
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release
cmake --build --preset release -j "$jobs"

case "$mode" in
  demo)
    walk=tests/data/lord-3dm-gx5-25/SensorConnectData_32
    ./build/bin/pdrnav run --config config/pdr-only.yaml --sensor lord-3dm-gx5-25 \
      --input "$walk.csv.gz" --output build/track-walk32.csv
    echo
    ./build/bin/pdrnav evaluate build/track-walk32.csv --gcp "${walk}_GCP.csv"
    ;;
  test)
    ctest --preset release -j "$jobs"
    ;;
esac
