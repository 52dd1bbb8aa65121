#!/usr/bin/env bash
# Runs every command of the README's "Using it" section exactly as written, in order, from the
# repository root (ctest: readme.commands). A README command that fails fails the test: what a
# new user copy-pastes must run. Commands write under build/ only.
#   bash tools/readme-commands.sh [README]
set -euo pipefail
cd "$(dirname "$0")/.."
readme=${1:-README.md}
[ -f "$readme" ] || { echo "readme-commands: $readme: no such file" >&2; exit 1; }

# The indented (code) lines between "## Using it" and the next "## ", continuations joined.
mapfile -t commands < <(awk '
  /^## / { inside = ($0 == "## Using it"); next }
  inside && /^    / {
    line = substr($0, 5)
    if (pending != "") line = pending " " line
    if (line ~ /\\$/) { sub(/[ ]*\\$/, "", line); pending = line; next }
    pending = ""
    gsub(/^[ ]+/, "", line)
    print line
  }' "$readme")
[ ${#commands[@]} -gt 0 ] || { echo "readme-commands: no commands under '## Using it' in $readme" >&2; exit 1; }

n=0
for c in "${commands[@]}"; do
  n=$((n + 1))
  echo "readme-commands: [$n/${#commands[@]}] $c"
  if ! bash -c "$c" >/tmp/readme-command.$$.log 2>&1; then
    echo "readme-commands: command $n failed: $c" >&2
    tail -20 /tmp/readme-command.$$.log >&2
    rm -f /tmp/readme-command.$$.log
    exit 1
  fi
done
rm -f /tmp/readme-command.$$.log
echo "readme-commands: all ${#commands[@]} commands ran"
