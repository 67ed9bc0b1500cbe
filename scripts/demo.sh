#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine (as root): install, build, run the demo.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/build.sh default
./build/release/apps/ferry check assets/scenarios/paper_sec5_transitions.yaml assets/scenarios/paper_sec5_ltl.yaml
