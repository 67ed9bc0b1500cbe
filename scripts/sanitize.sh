#!/usr/bin/env bash
# The sanitizer job: the asan preset (clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# LeakSanitizer on) builds a representative subset of the test suite and every libFuzzer target,
# runs those tests, one program per core at a time, then fuzzes each input format for a bounded,
# seeded time, one target per core at a time (scripts/fuzz.sh).
# Usage: scripts/sanitize.sh [FUZZ_SECONDS_PER_TARGET]   (default 20)
#
# The subset, chosen to keep CI under 30 minutes on 2 cores: the tests of common/, geometry/,
# scenario/ and ltl/, and the plant, manipulation and verifier tests of dynamics/ and verify/. Left out
# (they all run in the Release suite):
# * the cross-check against spin and lbt (it spends its time in those external programs) and the two
#   accuracy characterization tests, whose tables (docs/accuracy.md) are measured on the Release build
#   with GCC and are meant to move with the code, not with the compiler: clang shifts the last bits;
# * verify/'s acceleration-bound, FCL-distance and URDF-reader tests and dynamics/'s cooperative-group
#   test, for time (the verifier's strict mode, URDF reader and FCL distances run here through
#   verifier_test and body_model_test; the closed-chain grasp of dynamics/ does not);
# * navfn/ (whole simulated rounds, minutes under ASan), viz/ (Mesa's llvmpipe under ASan) and apps/
#   (the end-to-end runs of the whole program);
# * the planner's brute-force cross-checks (`*AgreeWithBruteForce`): they repeat the planner's code
#   paths of the other optimality tests thousands of times, and took 80 of the 89 s of that program.
# The asan preset is a unity build (CMAKE_UNITY_BUILD): a cold build of this subset took about 11 min
# instead of about 14 on the idle 2-core machine.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
fuzz_seconds="${1:-20}"
tests=(common/atomic_file_test common/output_ownership_test common/output_folder_test common/echoed_test common/read_file_test
       geometry/point_queries_test geometry/region_queries_test geometry/pair_queries_test
       geometry/pair_property_test geometry/pair_query_io_test
       geometry/kinematic_chain_test geometry/fit_test
       scenario/scenario_test scenario/trajectory_test
       ltl/ltl_formula_test ltl/ltl_rewrite_test ltl/ltl_translate_test ltl/ltl_hoa_test
       ltl/ltl_ts_counts_test ltl/ltl_ts_transitions_test ltl/ltl_planner_optimality_test
       ltl/ltl_planner_automata_test ltl/ltl_plan_io_test
       dynamics/plant_test dynamics/rigid_body_terms_test dynamics/manipulation_test dynamics/ellipsoid_shape_test
       verify/verifier_test verify/body_model_test verify/cooperative_test)
fuzzers=(fuzz_scenario_yaml fuzz_ltl_parser fuzz_hoa_reader fuzz_trajectory_csv fuzz_query_json fuzz_model_files
         fuzz_plan_json fuzz_trajectory_sidecar fuzz_command_line fuzz_dot_graph)
declare -A test_arguments=([ltl/ltl_planner_optimality_test]="--gtest_filter=-*AgreeWithBruteForce")
targets=()
for t in "${tests[@]}"; do targets+=("$(basename "$t")"); done
cmake --preset asan > /dev/null
cmake --build build/asan -j2 --target "${targets[@]}" "${fuzzers[@]}"
export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# One test program; its output is shown in one piece (one write) when it ends, one per core at a time.
run_sanitized_test() {
  local name=$1 log status=0
  log=$(mktemp)
  build/asan/tests/"$name" --gtest_brief=1 "${@:2}" > "$log.run" 2>&1 || status=$?
  { if [ "$status" = 0 ]; then echo "sanitize: $name"; else echo "sanitize: $name FAILED (exit $status)"; fi
    cat "$log.run"; } > "$log"
  cat "$log"
  rm -f "$log" "$log.run"
  return "$status"
}
export -f run_sanitized_test
# One line per program, no trailing blank (xargs -L would join the next line to it).
for t in "${tests[@]}"; do echo "$t${test_arguments[$t]:+ ${test_arguments[$t]}}"; done |
  xargs -P "$(nproc)" -L 1 bash -c 'run_sanitized_test "$@"' _ ||
  { echo "sanitize: some test program failed under ASan+UBSan (its output is above)"; exit 1; }
echo "sanitize: ${#tests[@]} test programs passed under ASan+UBSan"
bash scripts/fuzz.sh "$fuzz_seconds"
