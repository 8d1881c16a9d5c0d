#!/usr/bin/env bash
# Runs the libFuzzer targets of a fuzz build (make fuzz): each first replays its regressions (a crash it once
# found, tests/fuzz/regressions/NAME/), then fuzzes for SECONDS from its seeds, two targets at a time. Any
# crash, leak, sanitizer report or timeout fails the run; its input is left in BUILD/work/NAME/crash-* etc.
# usage: run.sh BUILD SECONDS NAME...
set -euo pipefail
build=$(cd "$1" && pwd) seconds=$2  # absolute: each target runs in its own work directory
shift 2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
t=$here/template

seeds() {  # the seed files of target $1, comma-separated
  case $1 in
    calibration) echo "$t/calibration.json,$(ls "$repo"/data/calibration/*.json | paste -sd,)" ;;
    recording_yaml) echo "$t/recording.yaml" ;;
    body_tracking) echo "$t/body_tracking.json" ;;
    depth_png) echo "$t/depth/000000.png" ;;
    pcd) echo "$t/cloud.pcd" ;;
    ply) echo "$t/cloud.ply" ;;
    mkv) echo "$repo/data/samples/real-k4a/recording.mkv" ;;
    trajectory | config) echo "" ;;
  esac
}

one() {
  local name=$1 bin=$build/tests/fuzz/fuzz_$1 work=$build/work/$1
  rm -rf "$work" && mkdir -p "$work/corpus"
  local log=$work/fuzz.log
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  if compgen -G "$here/regressions/$name/*" > /dev/null; then
    "$bin" "$here"/regressions/"$name"/* > "$work/regressions.log" 2>&1 ||
      { echo "fuzz $name: a regression input fails again"; tail -30 "$work/regressions.log"; return 1; }
  fi
  local dirs=("$work/corpus")
  [ -d "$here/corpus/$name" ] && dirs+=("$here/corpus/$name")
  local s
  s=$(seeds "$name")
  (cd "$work" && "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    ${s:+-seed_inputs="$s"} "${dirs[@]}") > "$log" 2>&1 ||
    { echo "fuzz $name: FAILED (inputs in $work)"; grep -A25 -m1 "ERROR\|==ERROR\|runtime error\|deadly" "$log" || tail -30 "$log"; return 1; }
  echo "fuzz $name: clean, $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') runs in ${seconds} s, corpus $(ls "$work/corpus" | wc -l)"
}
export -f one seeds
export build seconds here repo t
printf '%s\n' "$@" | xargs -P 2 -I{} bash -c 'one {}'
