#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine (as root): install, build, run ctest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/build.sh default
ctest --preset default
