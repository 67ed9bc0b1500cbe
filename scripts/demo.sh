#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine (as root): install, build, validate the bundled
# scenarios, then run both of the paper's Sec. 5 experiments end to end into out/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/build.sh default
ferry=./build/release/apps/ferry
"$ferry" check assets/scenarios/paper_sec5_transitions.yaml assets/scenarios/paper_sec5_ltl.yaml
"$ferry" demo -o out
