#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine (as root): install, build, run ctest (Release),
# the hostile-resources stage (scripts/hostile.sh), then the sanitizer and fuzzing job
# (scripts/sanitize.sh) with 10 s of fuzzing per target. The benchmarks (bench/) are not built here:
# they measure, they test nothing, and CI's 30-minute budget on 2 cores has no room for them;
# `bash scripts/build.sh` (the default preset) builds them.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/build.sh default -DFERRY_WERROR=ON -DFERRY_BUILD_BENCH=OFF
ctest --preset default
bash scripts/hostile.sh build/release/apps/ferry
bash scripts/sanitize.sh 10
