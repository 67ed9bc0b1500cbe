#!/usr/bin/env bash
# Time of `ferry run`'s figure stage (issue 16's target: figures and video in under 30 s) on the two
# 3-agent scenarios of bench/scenarios/. Each scenario runs twice, with figures and with
# --no-figures; printed per run: the load average at its start, the whole run's wall and CPU time
# (user + system, all threads: bash's `times`), and the figure stage's wall time from timing.json.
# The CPU difference between the two runs of a scenario is what its figures cost (the simulation is
# deterministic). On a shared machine wall times follow the load; CPU times much less.
# Usage: bench/run_figures_time.sh [FERRY_BINARY]   (default build/release/apps/ferry)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ferry=$(realpath "${1:-build/release/apps/ferry}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# CPU seconds (user + system) of this shell's finished children so far (`times` must run in this
# shell, not in a command substitution's subshell).
children_cpu() {
  times > "$work/times"
  awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$work/times"
}

for scenario in three_agents_one_object three_agents_two_objects; do
  for mode in figures no-figures; do
    flags=(--quiet)
    [ "$mode" = no-figures ] && flags+=(--no-figures)
    load=$(cut -d' ' -f1 /proc/loadavg)
    children_cpu > "$work/cpu0"
    t0=$(date +%s%N)
    "$ferry" run "bench/scenarios/$scenario.yaml" -o "$work/$scenario-$mode" "${flags[@]}" > /dev/null || true
    wall=$(( ($(date +%s%N) - t0) / 1000000 ))
    children_cpu > "$work/cpu1"
    cpu=$(awk -v a="$(cat "$work/cpu0")" -v b="$(cat "$work/cpu1")" 'BEGIN { printf "%.1f", b - a }')
    figures=$(grep -oE '"figures": *[-+0-9.eE]+' "$work/$scenario-$mode/timing.json" | sed 's/.*: *//')
    printf '%-26s %-10s load %5s   run wall %6.1f s  CPU %6s s   figures wall %5.1f s\n' \
      "$scenario" "$mode" "$load" "$(awk -v w="$wall" 'BEGIN { print w / 1000 }')" "$cpu" "$figures"
  done
done
