#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded, seeded time on its seed corpus (asan preset build).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
# Fails on any crash, sanitizer report, or input that takes more than 5 s (a valid scenario whose carry
# is derived, a compass search over the arm's self-contact, takes 2.4 s under ASan and 0.1 s in
# Release, so 1 s would fail on correct inputs); a crashing input is left
# in build/asan/fuzz-artifacts/ to be added to tests/fuzz/regressions/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-60}"
build=build/asan/tests/fuzz
artifacts=build/asan/fuzz-artifacts
mkdir -p "$artifacts"
export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# One target: its corpus and regressions copied to a scratch folder, fuzzed, and its report shown in
# one piece (one write), so that the targets running at once do not interleave their lines.
fuzz_one() {
  local target=$1 work log status=0
  work=$(mktemp -d)
  cp "tests/fuzz/corpus/$target"/* "$work"/
  [ -d "tests/fuzz/regressions/$target" ] && cp "tests/fuzz/regressions/$target"/* "$work"/ 2>/dev/null || true
  log="$work.log"
  "$build/$target" "$work" -seed=1 -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$artifacts/$target-" -print_final_stats=1 > "$log" 2>&1 || status=$?
  if [ "$status" = 0 ]; then
    { echo "fuzz: $target for ${seconds}s"; tail -n 4 "$log"; } > "$work.report"
  else
    { tail -n 60 "$log"  # the sanitizer's or libFuzzer's report
      echo "fuzz: $target failed; the input is in $artifacts/ (add it to tests/fuzz/regressions/$target/)"; } > "$work.report"
  fi
  cat "$work.report"
  rm -rf "$work" "$log" "$work.report"
  return "$status"
}
export -f fuzz_one
export build artifacts seconds
# One target per core at a time (each is single-threaded); xargs runs them all and fails if any failed.
if ! ls tests/fuzz/corpus | xargs -P "$(nproc)" -I{} bash -c 'fuzz_one "$1"' _ {}; then
  echo "fuzz: some target failed (its report is above)"
  exit 1
fi
echo "fuzz: all targets ran without a crash"
