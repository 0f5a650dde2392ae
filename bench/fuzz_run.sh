#!/bin/sh
# Runs each libFuzzer target of `make fuzz` for SECONDS and prints its
# executions, executions per second, peak memory and the crashes found.
#
#   bench/fuzz_run.sh SECONDS [TARGET...]     (default: every target)
#
# Targets are language, converse, images, config_files, map_decoders. The
# corpus grows in build-fuzz/corpus/TARGET (seeded from tests/fuzz/corpus);
# crashing inputs land in build-fuzz/crashes/TARGET. One target at a time
# uses one core; run two of these on two cores for two targets at once.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD_DIR:-build}-fuzz
[ $# -ge 1 ] || { echo "usage: $0 SECONDS [TARGET...]" >&2; exit 2; }
SECONDS_EACH=$1
shift
TARGETS=${*:-language converse images config_files map_decoders}
printf '%-14s %8s %8s %12s %8s %8s %8s\n' target wall_s cpu_s executions exec/s rss_mb crashes
for target in $TARGETS; do
  binary=$BUILD/fuzz/fuzz_$target
  [ -x "$binary" ] || { echo "$binary is missing: run make fuzz" >&2; exit 1; }
  corpus=$BUILD/corpus/$target
  crashes=$BUILD/crashes/$target
  mkdir -p "$corpus" "$crashes"
  [ -d tests/fuzz/corpus/$target ] && cp -n tests/fuzz/corpus/$target/* "$corpus"/ 2>/dev/null || true
  log=$BUILD/fuzz-$target.log
  : >"$log.start"
  # -timeout: an input slower than 10 s counts as a hang; -rss_limit_mb:
  # more than 2 GiB counts as a leak.
  /usr/bin/time -f '%e %U %S' -o "$log.time" "$binary" "$corpus" -max_total_time="$SECONDS_EACH" -print_final_stats=1 \
    -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$crashes/" \
    -close_fd_mask=1 >"$log" 2>&1 || true
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  # What this run left: crash-, leak-, timeout- and oom- files.
  found=$(find "$crashes" -type f -newer "$log.start" | wc -l)
  # CPU seconds, not wall: what a busy machine took away is not counted.
  wall=$(awk 'END { printf "%.0f", $1 }' "$log.time")
  cpu=$(awk 'END { printf "%.0f", $2 + $3 }' "$log.time")
  printf '%-14s %8s %8s %12s %8s %8s %8s\n' "$target" "$wall" "$cpu" \
    "${executions:-?}" "${rate:-?}" "${rss:-?}" "$found"
  [ "$found" -eq 0 ] || find "$crashes" -type f -newer "$log.start" | sed 's/^/  /'
done
