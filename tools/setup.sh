#!/usr/bin/env bash
# One-stop set-up for a fresh Debian 12 machine (run as root; only Debian's archive needed):
#   bash tools/setup.sh demo   install what is missing, build (Release), run a bundled real walk
#   bash tools/setup.sh test   install what is missing, build (Release), run the whole test suite,
#                              then again under ASan + UBSan (preset asan), then a 30 s run of
#                              every fuzz target (tools/fuzz.sh; preset fuzz, clang-14)
# Safe to re-run: packages already installed are skipped and the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-demo}
usage="usage: bash tools/setup.sh demo|test|build   (see the comment at the top of tools/setup.sh)"
case "$mode" in demo|test|build) ;; -h|--help) echo "$usage"; sed -n '2,7p' "$0"; exit 0 ;; *) echo "$usage" >&2; exit 2 ;; esac

# Debian 12 packages (see docs/dependencies.md for what each is for).
# Only what the build and the tests use; each package's reason is in docs/dependencies.md.
packages=(cmake g++ make libeigen3-dev libceres-dev libyaml-cpp-dev libgeographiclib-dev libcli11-dev
  libtinyxml2-dev zlib1g-dev libgtest-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  python3-dev python3-numpy pybind11-dev python3-pybind11
  libcpp-httplib-dev pkgconf libjs-leaflet)
# The fuzz targets (test mode only): clang-14 and its compiler-rt, which holds the libFuzzer,
# ASan and UBSan runtimes that -fsanitize=fuzzer,address,undefined links (only a Recommends
# of clang-14, so --no-install-recommends would leave it out). The asan preset uses g++.
# gdal-bin: the export tests read the KML, GeoJSON and GPX files back with GDAL's ogrinfo.
# openssl: the DDS Security test makes its certificates with tools/make-test-pki.sh.
# python3-pytest: the Python module's tests (ctest python.pytest, tests/python).
# chromium, nodejs, npm: the browser console's tests (tests/browser) drive Debian's Chromium
# with puppeteer-core from the npm registry; a machine that has Node.js already keeps its own.
if [ "$mode" = test ]; then
  packages+=(clang-14 libclang-rt-14-dev gdal-bin openssl python3-pytest chromium)
  command -v node >/dev/null || packages+=(nodejs)
  command -v npm >/dev/null || packages+=(npm)
fi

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
    # The one deployment for every environment (docs/contexts.md); indoors without a site the
    # classifier says unknown, where HDE keeps the corridors straight.
    ./build/bin/pdrnav run --config config/auto.yaml --sensor lord-3dm-gx5-25 \
      --input "$walk.csv.gz" --output build/track-walk32.csv
    echo
    ./build/bin/pdrnav evaluate build/track-walk32.csv --gcp "${walk}_GCP.csv"
    ;;
  test)
    # puppeteer-core at the version in package-lock.json; it never downloads a browser.
    if ! (cd tests/browser && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error); then
      echo "setup: npm ci failed: the browser tests need puppeteer-core from the npm registry; behind a" \
        "TLS-intercepting proxy give npm its CA: NODE_EXTRA_CA_CERTS=/path/ca.crt bash tools/setup.sh test" >&2
      exit 1
    fi
    ctest --preset release -j "$jobs"
    # The same suite under ASan (with LeakSanitizer) and UBSan; any report fails its test
    # (the asan test preset sets ASAN_OPTIONS/UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1).
    start=$(date +%s)
    cmake --preset asan
    cmake --build --preset asan -j "$jobs"
    ctest --preset asan -j "$jobs"
    echo "setup: asan build and suite: $(( $(date +%s) - start )) s"
    # Short fuzz runs: the harnesses build and the seeds still pass; tools/fuzz.sh 3600 is the long run.
    bash tools/fuzz.sh --jobs "$jobs" 30
    ;;
esac
