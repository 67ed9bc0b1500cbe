#!/usr/bin/env bash
# Whole-process wall time of `ferry` commands that need neither physics nor rendering (issue target:
# at most 50 ms each on the 2-core machine), and the per-call time of `ferry ltl` over the 320
# pattern formulas of tests/ltl/data/spot29_pattern_sizes.csv (compare with Spot 2.9's ltl2tgba on
# the same list: ~47 ms per call on this machine kind, most of it start-up).
# Usage: bench/startup.sh [FERRY_BINARY] [REPEATS]   (defaults build/release/apps/ferry, 21)
# Prints the median and the largest of REPEATS runs per command, in milliseconds. Run it on an idle
# machine: it measures wall time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ferry=$(realpath "${1:-build/release/apps/ferry}")
repeats="${2:-21}"
scenario=assets/scenarios/paper_sec5_transitions.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
query=tests/fuzz/corpus/fuzz_query_json/batch.json

now_ns() { date +%s%N; }
# median and max of the wall times (ms) of REPEATS runs of the command line "$@"
measure() {
  local name=$1; shift
  local times=()
  for _ in $(seq "$repeats"); do
    local t0; t0=$(now_ns)
    "$@" > /dev/null 2>&1 || true
    times+=($(( ($(now_ns) - t0) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v name="$name" '{ v[NR] = $1 } END {
    printf "%-28s median %6.1f ms   max %6.1f ms\n", name, v[int((NR + 1) / 2)] / 1000, v[NR] / 1000 }'
}

measure "ferry --help" "$ferry" --help
measure "ferry ltl 'G F a'" "$ferry" ltl 'G F a'
measure "ferry check" "$ferry" check "$scenario"
measure "ferry plan" "$ferry" plan "$scenario" -o "$work/plan.json"
measure "ferry query" "$ferry" query "$query"
measure "ferry run --help (ferry-full)" "$ferry" run --help

# ferry ltl once per pattern formula (both polarities are rows of the CSV)
tail -n +2 tests/ltl/data/spot29_pattern_sizes.csv | tr -d '\r' | sed 's/,[0-9]*,[0-9]*,[0-9]*,[0-9]*,[0-9]*$//' > "$work/formulas.txt"
count=$(wc -l < "$work/formulas.txt")
t0=$(now_ns)
while IFS= read -r formula; do "$ferry" ltl "$formula" > /dev/null; done < "$work/formulas.txt"
elapsed_us=$(( ($(now_ns) - t0) / 1000 ))
awk -v us="$elapsed_us" -v n="$count" 'BEGIN { printf "ferry ltl, %d pattern formulas: %.1f ms per call\n", n, us / n / 1000 }'
