#!/usr/bin/env bash
# Builds the `fuzz` preset (clang-14, libFuzzer + ASan + UBSan) and runs the fuzz targets of
# tests/fuzz/, one after the other, each for SECONDS on a working copy of its seed corpus.
# Run `bash tools/fuzz.sh --help` for the options.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
usage: bash tools/fuzz.sh [options] [SECONDS_PER_TARGET] [TARGET...]

Builds the `fuzz` CMake preset (build-fuzz/, clang-14) and runs each libFuzzer target of
tests/fuzz/ for SECONDS_PER_TARGET seconds (default 3600), then prints a table: target,
runs, execs per second, coverage gained, new corpus units, crashes. Exits 1 if any target
crashed (a crash, sanitizer report, leak, timeout or out-of-memory), 2 on a usage or build
error, 0 otherwise.

TARGET is a name such as imu_log or fuzz_imu_log; default: every target. Before fuzzing, a
target replays its saved findings (tests/fuzz/regressions/<target>/); a failure there counts
as a crash.

Each target runs with -timeout=10 -rss_limit_mb=2048, its own -max_len and dictionary
(tests/fuzz/dict/), on build-fuzz/fuzz-work/<target>/corpus: the repository's seeds
(tests/fuzz/corpus/<target>/, never written to) plus whatever earlier runs found there.
Findings go to build-fuzz/fuzz-work/<target>/artifacts-<time>/, the log to .../fuzz.log.

options:
  --json        print the table as one JSON object on stdout (progress stays on stderr)
  --fresh       start from the repository's seeds only (drop earlier runs' corpus)
  --no-build    do not configure/build; use the binaries in build-fuzz/bin/fuzz
  --jobs N      build parallelism (default: min(2, nproc))
  --list        list the targets and exit
  -h, --help    this text
EOF
}

# target  max_len  dictionary (tests/fuzz/dict/, "-" for none)
targets_table() {
  cat <<'EOF'
imu_log              4096  imu_csv.dict
imu_log_sensor       8192  imu_csv.dict
imu_log_blocks       2048  imu_csv.dict
sensor_profile       4096  sensor_profile.dict
run_config          16384  run_config.dict
mag_calibration      4096  mag_calibration.dict
ground_truth         4096  truth_csv.dict
track_file           4096  truth_csv.dict
sim_truth            8192  truth_csv.dict
plugin_output         800  -
live_messages       20573  live_messages.dict
console_command      2048  console_command.dict
pdr_core             2048  -
EOF
}

json=0 fresh=0 build=1 jobs=
seconds=3600
selected=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --json) json=1 ;;
    --fresh) fresh=1 ;;
    --no-build) build=0 ;;
    --jobs) [ $# -ge 2 ] || { echo "fuzz.sh: --jobs needs a number" >&2; exit 2; }; jobs=$2; shift ;;
    --list) targets_table | awk '{print $1}'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *)
      if [ ${#selected[@]} -eq 0 ] && [[ "$1" =~ ^[0-9]+$ ]] && [ -z "${seconds_given:-}" ]; then
        seconds=$1 seconds_given=1
      else
        selected+=("${1#fuzz_}")
      fi ;;
  esac
  shift
done
[ "$seconds" -gt 0 ] || { echo "fuzz.sh: SECONDS_PER_TARGET must be > 0" >&2; exit 2; }

declare -A max_len dict
all=()
while read -r name len d; do
  all+=("$name"); max_len[$name]=$len; dict[$name]=$d
done < <(targets_table)
if [ ${#selected[@]} -eq 0 ]; then selected=("${all[@]}"); fi
for t in "${selected[@]}"; do
  [ -n "${max_len[$t]:-}" ] || { echo "fuzz.sh: unknown target '$t' (known: ${all[*]})" >&2; exit 2; }
done

log() { echo "fuzz.sh: $*" >&2; }

if [ "$build" -eq 1 ]; then
  command -v clang++-14 >/dev/null || { log "clang++-14 not found (apt-get install clang-14 libclang-rt-14-dev libfuzzer-14-dev)"; exit 2; }
  [ -n "$jobs" ] || jobs=$(( $(nproc 2>/dev/null || echo 2) < 2 ? 1 : 2 ))
  log "configuring and building the fuzz preset (build-fuzz, -j$jobs)..."
  mkdir -p build-fuzz
  if ! { cmake --preset fuzz && cmake --build --preset fuzz -j "$jobs"; } >build-fuzz/build.log 2>&1; then
    tail -n 60 build-fuzz/build.log >&2; log "build failed (build-fuzz/build.log)"; exit 2
  fi
fi

bin_dir=build-fuzz/bin/fuzz
work_root=build-fuzz/fuzz-work
mkdir -p "$work_root"
# Sanitizer reports must end the run (libFuzzer then saves the input); UBSan is also built
# with -fno-sanitize-recover, this makes it explicit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

# Last value of "key: N" in a libFuzzer status/stat line of the log.
last_field() { grep -oE "$2[: ]+[0-9]+" "$1" | tail -n 1 | grep -oE '[0-9]+$' || true; }

rows=() failed=0
total_start=$(date +%s)
for t in "${selected[@]}"; do
  exe=$bin_dir/fuzz_$t
  [ -x "$exe" ] || { log "$exe is missing (build the fuzz preset, or drop --no-build)"; exit 2; }
  work=$work_root/$t
  [ "$fresh" -eq 1 ] && rm -rf "$work/corpus"
  # Findings of earlier runs stay in their own artifacts-<time>/ folders.
  artifacts=$work/artifacts-$(date +%Y%m%d-%H%M%S)
  mkdir -p "$work/corpus" "$artifacts"
  # Seeds, flattened; the SOURCE.md license pointers are not inputs. Existing files stay.
  if [ -d tests/fuzz/corpus/$t ]; then
    find tests/fuzz/corpus/$t -type f ! -name '*.md' -print0 |
      while IFS= read -r -d '' f; do cp -n "$f" "$work/corpus/$(basename "$f")"; done
  fi
  flags=(-timeout=10 -rss_limit_mb=2048 -max_len="${max_len[$t]}" -print_final_stats=1
         -artifact_prefix="$artifacts/")
  [ "${dict[$t]}" != "-" ] && flags+=(-dict="tests/fuzz/dict/${dict[$t]}")

  crashes=0
  if [ -d tests/fuzz/regressions/$t ] && [ -n "$(find tests/fuzz/regressions/$t -type f ! -name '*.md')" ]; then
    mapfile -t saved < <(find tests/fuzz/regressions/$t -type f ! -name '*.md' | sort)
    log "$t: replaying ${#saved[@]} saved finding(s) from tests/fuzz/regressions/$t"
    if ! "$exe" "${flags[@]}" "${saved[@]}" >"$work/regressions.log" 2>&1; then
      log "$t: a saved finding still fails, see $work/regressions.log"
      crashes=1
    fi
  fi

  log "$t: fuzzing for ${seconds} s (max_len ${max_len[$t]}, log $work/fuzz.log)"
  start=$(date +%s)
  set +e
  "$exe" "${flags[@]}" -max_total_time="$seconds" "$work/corpus" >"$work/fuzz.log" 2>&1 &
  pid=$!
  # Progress once a minute: the latest libFuzzer status line.
  while kill -0 "$pid" 2>/dev/null; do
    for _ in $(seq 60); do kill -0 "$pid" 2>/dev/null || break; sleep 1; done
    if kill -0 "$pid" 2>/dev/null; then
      status=$(grep -E '^#[0-9]+' "$work/fuzz.log" | tail -n 1 | cut -c1-110)
      log "$t: $(( $(date +%s) - start )) s: ${status:-starting}"
    fi
  done
  wait "$pid"; rc=$?
  set -e
  elapsed=$(( $(date +%s) - start ))

  runs=$(last_field "$work/fuzz.log" 'stat::number_of_executed_units')
  [ -n "$runs" ] || runs=$(grep -oE '^#[0-9]+' "$work/fuzz.log" | tail -n 1 | tr -d '#' || true)
  eps=$(last_field "$work/fuzz.log" 'stat::average_exec_per_sec')
  new_units=$(last_field "$work/fuzz.log" 'stat::new_units_added')
  cov_start=$(grep -E 'INITED' "$work/fuzz.log" | grep -oE 'cov: [0-9]+' | head -n 1 | grep -oE '[0-9]+' || true)
  cov_end=$(grep -oE 'cov: [0-9]+' "$work/fuzz.log" | tail -n 1 | grep -oE '[0-9]+' || true)
  found=$(find "$artifacts" -type f | wc -l)
  [ "$found" -gt 0 ] || rmdir "$artifacts"
  crashes=$(( crashes + found ))
  if [ "$rc" -ne 0 ] && [ "$found" -eq 0 ]; then crashes=$(( crashes + 1 )); fi  # died without an artifact
  if [ "$crashes" -gt 0 ]; then
    failed=1
    log "$t: FAILED (exit $rc); artifacts: $(find "$artifacts" -type f | tr '\n' ' ')"
    grep -E '^(==[0-9]+==ERROR|SUMMARY|==FUZZ FINDING==)' "$work/fuzz.log" | head -n 5 >&2 || true
  else
    log "$t: ok, ${runs:-?} runs in ${elapsed} s"
  fi
  rows+=("$t ${runs:-0} ${eps:-0} ${cov_start:-0} ${cov_end:-0} ${new_units:-0} $crashes $elapsed")
done
total=$(( $(date +%s) - total_start ))

if [ "$json" -eq 1 ]; then
  printf '{"seconds_per_target":%s,"total_s":%s,"ok":%s,"targets":[' "$seconds" "$total" "$([ $failed -eq 0 ] && echo true || echo false)"
  sep=
  for r in "${rows[@]}"; do
    read -r t runs eps c0 c1 nu cr el <<<"$r"
    printf '%s{"target":"%s","runs":%s,"execs_per_s":%s,"cov_start":%s,"cov_end":%s,"new_coverage":%s,"new_units":%s,"crashes":%s,"seconds":%s}' \
      "$sep" "$t" "$runs" "$eps" "$c0" "$c1" "$(( c1 - c0 ))" "$nu" "$cr" "$el"
    sep=,
  done
  printf ']}\n'
else
  printf '%-16s %12s %9s %15s %9s %7s\n' target runs exec/s "coverage(+new)" new_units crashes
  for r in "${rows[@]}"; do
    read -r t runs eps c0 c1 nu cr el <<<"$r"
    printf '%-16s %12s %9s %15s %9s %7s\n' "$t" "$runs" "$eps" "$c1 (+$(( c1 - c0 )))" "$nu" "$cr"
  done
  echo "total ${total} s; $([ $failed -eq 0 ] && echo 'no crashes' || echo 'CRASHES: see build-fuzz/fuzz-work/<target>/')"
fi
exit "$failed"
