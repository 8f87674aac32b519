#!/usr/bin/env bash
# Wall time of `verify --jobs 1` against `--jobs 2` (issue #15: 2 threads on 2 cores
# should take at most 0.65x), and a check that both print the same bytes.
#
#   .ci/time_verify.sh [REPEATS]      (default 3; builds the release binary first)
#
# Prints the load average before each run: another build on the machine takes a core
# and hides the speed-up, so measure when the 1-minute load is well below 1.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"
cargo build --release --quiet
bin="${CARGO_TARGET_DIR:-target}/release/flapping_flight"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
ratios=()
for r in $(seq 1 "$repeats"); do
  declare -A wall
  for j in 1 2; do
    load="$(cut -d' ' -f1-3 /proc/loadavg)"
    start="$(date +%s.%N)"
    set +e
    "$bin" verify --quiet --jobs "$j" --json "$tmp/j$j.json" >"$tmp/j$j.txt"
    status=$?
    set -e
    end="$(date +%s.%N)"
    # 0: all pass; 3: none fails, one is inconclusive (docs/inconclusive.md). Anything
    # else is a broken run, not a timing.
    if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
      echo "verify --jobs $j exited $status" >&2
      exit 1
    fi
    wall[$j]="$(echo "$end - $start" | bc -l)"
    printf 'run %d  --jobs %d  %6.2f s   (load average before: %s)\n' "$r" "$j" "${wall[$j]}" "$load"
  done
  cmp -s "$tmp/j1.txt" "$tmp/j2.txt" || { echo "the tables differ" >&2; exit 1; }
  cmp -s "$tmp/j1.json" "$tmp/j2.json" || { echo "the JSON differs" >&2; exit 1; }
  ratio="$(echo "${wall[2]} / ${wall[1]}" | bc -l)"
  ratios+=("$ratio")
  printf 'run %d  jobs 2 / jobs 1 = %.3f   (outputs byte-identical)\n' "$r" "$ratio"
done
printf 'ratios: %s  (target <= 0.65)\n' "$(printf '%.3f ' "${ratios[@]}")"
