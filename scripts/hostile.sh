#!/usr/bin/env bash
# The hostile-resources stage (docs/robustness.md, "Hostile inputs"): inputs built to exhaust time or
# memory — endless devices, FIFOs, folders, oversized files, huge automata, transition systems and
# meshes, absurd option values — each run under a 2 GiB address-space limit and a timeout. A case
# fails on a signal, a timeout, an exit code other than the expected one, a missing token in the
# output, or any file left in its empty working folder by a run that exited 2 (bad input). Runs that
# end in a status (exit 1) may write only the declared result (plan.json).
#
# The heavy inputs are generated here at run time (in a temporary folder), never committed.
# Usage: scripts/hostile.sh [FERRY_BINARY]   (default build/release/apps/ferry)
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source_dir=$(pwd)
ferry=$(realpath "${1:-build/release/apps/ferry}")
memory_kib=$((2 * 1024 * 1024))
timeout_s=60
work=$(mktemp -d /tmp/ferry-hostile.XXXXXX)
trap 'rm -rf "$work"' EXIT
inputs="$work/inputs"
mkdir -p "$inputs"
scenarios="$source_dir/assets/scenarios"
failures=0
cases=0

# ---- inputs ------------------------------------------------------------------------------------
mkfifo "$inputs/fifo"
mkdir "$inputs/folder"
truncate -s 100M "$inputs/huge.yaml"        # sparse: costs no disk
truncate -s 1G "$inputs/huge.csv"

# A scenario of K regions on a circle (4.4 m apart, radius 1) and N agents, agent i in region i with
# the task G F a<i> served there: valid for every command, its TS has ~K^N states.
make_scenario() {
  local K=$1 N=$2 file=$3
  awk -v K="$K" -v N="$N" -v models="$source_dir/assets/models" 'BEGIN {
    R = K * 4.4 / (2 * 3.141592653589793); if (R < 3) R = 3
    printf "name: hostile-K%dN%d\nworkspace: {center: [0, 0, 0], radius: %.3f}\nregions:\n", K, N, R + 3
    for (k = 1; k <= K; ++k)
      printf "  - {name: r%d, center: [%.4f, %.4f, 0.2], radius: 1.0}\n", k, R * cos(2 * 3.141592653589793 * k / K), R * sin(2 * 3.141592653589793 * k / K)
    printf "checks: {region_workspace_clearance: false}\nagents:\n"
    for (i = 1; i <= N; ++i)
      printf "  - {name: a%d, model: %s/paper_agent.urdf, start: r%d, park: [-0.17, 0.0, 1.5707963267948966], labels: {r%d: [a%d]}, task: \"G F a%d\"}\n", i, models, i, i, i, i
  }' > "$file"
}
make_scenario 16 8 "$inputs/k16n8.yaml"
make_scenario 32 6 "$inputs/k32n6.yaml"
make_scenario 32 2 "$inputs/k32n2.yaml"
make_scenario 2000 1 "$inputs/k2000.yaml"
make_scenario 100000 1 "$inputs/k100000.yaml"

# HOA automata over the paper scenario's service "red": a ring of 16,384 states, and 65,536 states
# each with a self-loop (the most kMaxHoaStates allows).
awk 'BEGIN { n = 16384; printf "HOA: v1\nStates: %d\nStart: 0\nAP: 1 \"red\"\nAcceptance: 1 Inf(0)\n--BODY--\n", n
  for (s = 0; s < n; ++s) printf "State: %d {0}\n[0] %d\n[!0] %d\n", s, (s + 1) % n, s
  print "--END--" }' > "$inputs/ring16384.hoa"
awk 'BEGIN { n = 65536; printf "HOA: v1\nStates: %d\nStart: 0\nAP: 1 \"red\"\nAcceptance: 1 Inf(0)\n--BODY--\n", n
  for (s = 0; s < n; ++s) printf "State: %d {0}\n[t] %d\n", s, s
  print "--END--" }' > "$inputs/loops65536.hoa"

# Graphviz: 200,000 nodes in a chain, and a syntax error.
awk 'BEGIN { print "digraph ts {"; for (s = 0; s < 200000; ++s) printf "  s%d -> s%d;\n", s, s + 1; print "}" }' > "$inputs/chain200k.dot"
printf 'digraph ts {\n  s0 -> s1;\n  s1 -> -> s0;\n}\n' > "$inputs/syntax_error.dot"

# Meshes: a 189-byte PLY declaring 10^9 vertices; OBJs of points on a sphere (fan triangles): 1,000,001
# vertices (60 MB, beyond the file size limit) and 20,001 (one beyond kMaxMeshVertices); a cube.
{ printf 'ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n'
  printf 'element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n'; } > "$inputs/billion.ply"
awk 'BEGIN { n = 1000001; srand(1)
  for (v = 0; v < n; ++v) { z = 2 * rand() - 1; a = 6.283185307179586 * rand(); r = sqrt(1 - z * z); printf "v %.6f %.6f %.6f\n", r * cos(a), r * sin(a), z }
  for (v = 2; v < n; ++v) printf "f 1 %d %d\n", v, v + 1 }' > "$inputs/sphere1m.obj"
awk 'BEGIN { n = 20001; srand(2)
  for (v = 0; v < n; ++v) { z = 2 * rand() - 1; a = 6.283185307179586 * rand(); r = sqrt(1 - z * z); printf "v %.6f %.6f %.6f\n", r * cos(a), r * sin(a), z }
  for (v = 2; v < n; ++v) printf "f 1 %d %d\n", v, v + 1 }' > "$inputs/sphere20001.obj"
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n' > "$inputs/cube.obj"

# A two-sample trajectory of the paper scenario, 10 s long (for the video frame count).
sed -n 1p "$source_dir/tests/bad_inputs/traj_nan.csv" > "$inputs/two_samples.csv"
sed -n 2p "$source_dir/tests/bad_inputs/traj_nan.csv" | sed 's/nan/1.5707963267948966/' >> "$inputs/two_samples.csv"
sed -n 2p "$source_dir/tests/bad_inputs/traj_nan.csv" | sed 's/nan/1.5707963267948966/; s/^0\.0,/10.0,/' >> "$inputs/two_samples.csv"

# ---- the cases ---------------------------------------------------------------------------------
# run_case NAME EXPECTED_EXIT TOKEN ARGS...: runs ferry ARGS in an empty folder under the limits.
run_case() {
  local name=$1 expected=$2 token=$3
  shift 3
  cases=$((cases + 1))
  local folder="$work/cases/$name"
  mkdir -p "$folder"
  local started=$SECONDS
  (cd "$folder" && ulimit -v "$memory_kib" && exec /usr/bin/time -f '%e %M' -o "$work/time.$name" \
    timeout --signal=KILL "$timeout_s" "$ferry" "$@") > "$work/out.$name" 2>&1
  local code=$?
  local seconds peak_kib
  read -r seconds peak_kib < <(tail -n 1 "$work/time.$name" 2>/dev/null || echo "? ?")
  local written
  written=$(cd "$folder" && find . -mindepth 1 | sort | tr '\n' ' ')
  local verdict=ok
  if [ "$code" -ne "$expected" ]; then verdict="exit $code, expected $expected"; fi
  if [ "$code" -ge 124 ]; then verdict="killed or timed out (exit $code)"; fi
  if ! grep -qF -- "$token" "$work/out.$name"; then verdict="${verdict/#ok/}; output lacks '$token'"; fi
  if [ "$expected" -eq 2 ] && [ -n "$written" ]; then verdict="${verdict/#ok/}; wrote $written"; fi
  if [ "$expected" -eq 1 ] && [ -n "$written" ] && [ "$written" != "./plan.json " ]; then verdict="${verdict/#ok/}; wrote $written"; fi
  printf '%-28s exit %3d  %6.2f s  %5d MiB  %s\n' "$name" "$code" "$seconds" "$((peak_kib / 1024))" "$verdict"
  if [ "$verdict" != ok ]; then
    failures=$((failures + 1))
    sed 's/^/    | /' "$work/out.$name" | head -n 5
  fi
}

paper="$scenarios/paper_sec5_ltl.yaml"
echo "hostile inputs: ulimit -v ${memory_kib} KiB, timeout ${timeout_s} s, $ferry"
run_case scenario-dev-zero      2 "is not a regular file" check /dev/zero
run_case scenario-fifo          2 "is not a regular file" check "$inputs/fifo"
run_case scenario-folder        2 "is a folder"           check "$inputs/folder"
run_case scenario-100mib        2 "is larger than"        check "$inputs/huge.yaml"
run_case query-dev-urandom      2 "is not a regular file" query /dev/urandom
run_case automaton-dev-zero     2 "is not a regular file" plan "$paper" --automaton /dev/zero
run_case plan-file-fifo         2 "is not a regular file" simulate "$paper" --plan "$inputs/fifo"
run_case verify-csv-dev-zero    2 "is not a regular file" verify "$paper" /dev/zero
run_case verify-csv-1gib        2 "is larger than"        verify "$paper" "$inputs/huge.csv"
run_case render-dot-dev-zero    2 "is not a regular file" render "$paper" --figure fig3 --dot /dev/zero -o fig3.svg
run_case render-trajectory-fifo 2 "is not a regular file" render "$paper" "$inputs/fifo" --figure timeseries
run_case hoa-ring-16384         1 "budget_exceeded"       plan "$paper" --automaton "$inputs/ring16384.hoa"
run_case hoa-loops-65536        1 "budget_exceeded"       plan "$paper" --automaton "$inputs/loops65536.hoa"
run_case plan-k16-n8            1 "budget_exceeded"       plan "$inputs/k16n8.yaml"
run_case plan-k32-n6            1 "budget_exceeded"       plan "$inputs/k32n6.yaml"
run_case plan-k32-n6-ulimit     1 "refused more memory"   plan "$inputs/k32n6.yaml" --max-memory 100000
run_case plan-k32-n6-deadline   1 "time limit of 0.3 s"   plan "$inputs/k32n6.yaml" --max-memory 100000 --max-seconds 0.3
run_case check-2000-regions     2 "at most 32 regions"    check "$inputs/k2000.yaml"
run_case check-100000-regions   2 "is larger than 1 MiB"  check "$inputs/k100000.yaml"
run_case render-fig3-k32        2 "more than Graphviz draws" render "$inputs/k32n2.yaml" --figure fig3 -o fig3.svg
run_case render-dot-200k-nodes  2 "too many to draw"      render "$paper" --figure fig3 --dot "$inputs/chain200k.dot" -o fig3.svg
run_case render-dot-syntax      2 "syntax error"          render "$paper" --figure fig3 --dot "$inputs/syntax_error.dot" -o fig3.svg
run_case fit-ply-billion        2 "more than a file of"   fit "$inputs/billion.ply"
run_case fit-obj-1m-vertices    2 "is larger than 32 MiB" fit "$inputs/sphere1m.obj"
run_case fit-obj-20001-vertices 2 "vertices, at most"     fit "$inputs/sphere20001.obj"
run_case fit-k-64               2 "not in range"          fit "$inputs/cube.obj" -k 64
run_case video-speed-1e-9       2 "frames, at most"       render "$paper" "$inputs/two_samples.csv" --video v.mp4 --speed 1e-9
run_case video-speed-1e-6       2 "frames, at most"       render "$paper" "$inputs/two_samples.csv" --video v.mp4 --speed 1e-6

echo "hostile inputs: $cases cases, $failures failed"
[ "$failures" -eq 0 ]
