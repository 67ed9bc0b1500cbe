#!/usr/bin/env bash
# Throughput of `ferry campaign`: a 40-instance campaign of Fig. 2-sized rounds (the paper's Sec. 5
# transition round, 40 seeds) with -j 1 and then -j 2; prints both wall times and the speed-up
# (target ≥ 1.8 on the 2-core machine, docs/campaigns.md). A measurement, not a test.
# Usage: bench/campaign_speedup.sh FERRY [SCRATCH]
set -euo pipefail
ferry=$(realpath "$1")
scratch=${2:-$(mktemp -d)}
source_dir=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$scratch"
cat > "$scratch/fig2x40.yaml" <<SPEC
name: fig2x40
base: $source_dir/assets/scenarios/paper_sec5_transitions.yaml
seeds: {from: 1, to: 40}
keep: summaries
SPEC
cd "$scratch"
# The two campaign folders are this script's own: existing ones may be somebody else's, so they are
# refused rather than removed.
for folder in j1 j2; do
  if [ -e "$folder" ]; then echo "campaign_speedup: $scratch/$folder exists; give an empty SCRATCH folder" >&2; exit 2; fi
done
for jobs in 1 2; do
  start=$(date +%s.%N)
  "$ferry" campaign fig2x40.yaml -o "j$jobs" -j "$jobs" --quiet
  end=$(date +%s.%N)
  echo "$end - $start" | bc > "wall_j$jobs"
  echo "campaign_speedup: -j $jobs: $(cat "wall_j$jobs") s for 40 instances"
done
work=$(awk -F, 'NR > 1 { s += $NF } END { printf "%.3f", s }' j1/campaign.csv)
echo "campaign_speedup: speed-up -j 2 over -j 1: $(echo "scale=3; $(cat wall_j1) / $(cat wall_j2)" | bc)"
echo "campaign_speedup: overhead per instance at -j 1: $(echo "scale=4; ($(cat wall_j1) - $work) / 40" | bc) s (campaign wall time minus the instances' own wall_total, over 40)"
