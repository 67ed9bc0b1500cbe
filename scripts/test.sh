#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine (as root): install, build, run ctest (Release),
# the hostile-resources stage (scripts/hostile.sh), then the sanitizer and fuzzing job
# (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/build.sh default -DFERRY_WERROR=ON
ctest --preset default
bash scripts/hostile.sh build/release/apps/ferry
bash scripts/sanitize.sh 20
