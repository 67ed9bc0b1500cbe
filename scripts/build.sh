#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds a CMake preset (default: Release).
# Usage: scripts/build.sh [PRESET] [CMAKE_CONFIGURE_ARGS...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
preset="${1:-default}"
bash scripts/setup.sh
cmake --preset "$preset" "${@:2}" > /dev/null
cmake --build --preset "$preset"
