#!/usr/bin/env bash
# Runs every command of the project on the WG2 model with two builds and compares what they print
# and write, byte for byte, after masking what varies from run to run (wall-clock times, and the
# certificate's solver seconds with the SHA-256 of the file that holds them). A refactoring that
# must not change behaviour shows no difference:
#
#   tests/outputs/compare_commands.sh OLD_BIN_DIR NEW_BIN_DIR WORK_DIR
#
# OLD_BIN_DIR / NEW_BIN_DIR: the bin/ folders of the two builds (for example a build of the parent
# commit and of this one). Exit 0 when every output matches, 1 with the differences otherwise. Not
# run by ctest (it needs two builds); the inputs (simulated logs) are made once by OLD_BIN_DIR.
set -uo pipefail
old=$(cd "$1" && pwd); new=$(cd "$2" && pwd); work=$3
model=$(cd "$(dirname "$0")/../../examples/wg2" && pwd)/wg2.yaml
rm -rf "$work"; mkdir -p "$work/inputs" "$work/old" "$work/new"
inputs=$work/inputs

# Inputs, made once: constant-velocity runs of joint 1, an exciting run, a simulated log with truth.
for v in 0.05 0.15 0.3 0.7 1.0 1.5; do
  for sign in "" "-"; do
    "$old/wg2-simulate" --trajectory constant-velocity "--velocity=$sign$v,0" --duration 6 \
      --out "$inputs/cv_$sign$v.csv" > /dev/null 2>&1
  done
done
"$old/wg2-simulate" --trajectory exciting --duration 30 --out "$inputs/exciting.csv" > /dev/null 2>&1
"$old/wg2-simulate" --duration 4 --out "$inputs/log.csv" > /dev/null 2>&1

run_all() {  # run_all BIN OUT
  local bin=$1 out=$2
  cd "$out" || exit 1
  run() {  # run NAME COMMAND...: stdout, stderr and exit code
    local name=$1; shift
    "$@" > "$name.out" 2> "$name.err"; echo $? > "$name.rc"
  }
  run model_check "$bin/wg2-model" check
  run model_eval "$bin/wg2-model" eval --q 0.1,-0.3 --dq 0.5,-0.2
  run model_file "$bin/wg2-model" check --model "$model"
  run design "$bin/wg2-design-gains" --out design.json --emit-header design.h
  run design_joint "$bin/wg2-design-gains" --omega-max 10,30 --out design_joint.json
  run design_paper "$bin/wg2-design-gains" --objective paper --out design_paper.json
  run design_infeasible "$bin/wg2-design-gains" --omega-max 0.01 --out design_infeasible.json
  run design_bad "$bin/wg2-design-gains" --omega-max 1,2,3
  run verify "$bin/wg2-verify-gains" design.json
  run verify_json "$bin/wg2-verify-gains" design.json --json
  sed 's/"alpha": \([0-9]\)/"alpha": 9\1/' design.json > alpha_too_high.json
  run verify_refuted "$bin/wg2-verify-gains" alpha_too_high.json
  run verify_refuted_json "$bin/wg2-verify-gains" alpha_too_high.json --json
  run simulate "$bin/wg2-simulate" --cert design.json --duration 3 --out sim_log.csv \
    --estimates sim_estimates.csv --plot sim.png
  run replay "$bin/wg2-replay" --cert design.json --log "$inputs/log.csv" --out replay.csv --plot replay.png
  run replay_refused "$bin/wg2-replay" --cert alpha_too_high.json --log "$inputs/log.csv" --out refused.csv
  run validate "$bin/wg2-validate-model" --log "$inputs/exciting.csv" --out validate.csv --plot validate.png
  local logs=()
  for f in "$inputs"/cv_*.csv; do logs+=(--log "$f"); done
  cp "$model" friction_model.yaml
  run friction "$bin/wg2-identify-friction" "${logs[@]}" --joint 1 --form smooth --points points.csv \
    --plot friction.png --update-model friction_model.yaml
  run friction_original "$bin/wg2-identify-friction" "${logs[@]}" --joint 1 --form original
  run friction_bad "$bin/wg2-identify-friction" "${logs[@]}" --joint 1 --form coulomb
  cp "$model" inertia_model.yaml
  run inertia "$bin/wg2-identify-inertia" --log "$inputs/exciting.csv" --update-model inertia_model.yaml \
    --plot inertia.png
  run udp_refused "$bin/wg2-observer-udp" --cert alpha_too_high.json --duration 1
  run soak_help "$bin/wg2-udp-soak" --help
  # The bridge and its soak client for a short run: only the format of their lines is compared.
  "$bin/wg2-observer-udp" --cert design.json --listen 127.0.0.1:47311 --duration 3 2> udp_bridge.err &
  local bridge=$!
  for _ in $(seq 1 100); do grep -q "listening on" udp_bridge.err 2>/dev/null && break; sleep 0.1; done
  run soak "$bin/wg2-udp-soak" --connect 127.0.0.1:47311 --duration 1
  wait $bridge; echo $? > udp_bridge.rc
  cd - > /dev/null || exit 1
}

# Masks what varies between two runs of the same build.
mask() {
  sed -E -i \
    -e 's#'"$old"'|'"$new"'#BIN#g' \
    -e 's/"seconds": [0-9.e+-]+/"seconds": T/g' \
    -e 's/[0-9]+\.[0-9]+ s\b/T s/g' \
    -e 's/\(T s, /(T s, /' \
    -e 's/"(Solve_Succeeded)", ([0-9]+), [0-9.e+-]+/"\1", \2, T/' \
    -e 's/[0-9a-f]{64}/SHA/g' \
    -e '/\] running: /d' \
    "$@"
}

run_all "$old" "$work/old"
run_all "$new" "$work/new"
for side in old new; do
  mask $(find "$work/$side" -type f ! -name '*.png')
  # The UDP run: only the shape of its lines (its figures are latencies and counts).
  sed -E -i 's/[0-9]+(\.[0-9]+)?/N/g' "$work/$side"/soak.out "$work/$side"/soak.err "$work/$side"/udp_bridge.err
done
status=0
diff -r "$work/old" "$work/new" > "$work/diff.txt" && echo "every output matches ($(ls "$work/new" | wc -l) files)" || {
  status=1; echo "outputs differ:"; cat "$work/diff.txt"; }
exit $status
