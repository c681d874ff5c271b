#!/usr/bin/env bash
# The commands as a user runs them (ctest, tests/drivers): exit codes of docs/conventions.md section 8, and a log
# written by wg2-simulate replayed by wg2-replay to a byte-identical estimates file.
#   command_exit_codes.sh BIN_DIR WORK_DIR
set -uo pipefail
. "$(dirname "$0")/../testing/command_checks.sh" "$1" "$2"
expect 0 "$bin/wg2-design-gains" --omega-max 20 --out gains.json
printf 't,tau_int1,tau_int2\n0,0,0\n1,0,0\n1.01,0.2,-0.05\n' > profile.csv
expect 0 "$bin/wg2-simulate" --cert gains.json --profile profile.csv --duration 3 --torque-noise 0.001 \
  --out log.csv --estimates online.csv
expect 0 "$bin/wg2-replay" --cert gains.json --log log.csv --out replayed.csv
cmp online.csv replayed.csv || fail "replayed estimates differ from the online ones"
# Bad input: exit 1 with a message naming the problem, and no output file.
expect 1 "$bin/wg2-replay" --cert gains.json --log log.csv
grep -q -- "--out" err.txt || fail "missing --out not named"
sed 's/"rate_hz": 1000/"rate_hz": 500/' gains.json > gains500.json
expect 1 "$bin/wg2-replay" --cert gains500.json --log log.csv --out never.csv
grep -q "log.csv: t: the log's median time step is 0.001 s (1000 Hz)" err.txt ||
  { cat err.txt >&2; fail "a 1 kHz log against a 500 Hz certificate: the log's rate not named"; }
[ ! -e never.csv ] || fail "estimates written for a refused log"
# Gains designed for omega_max 60 in a certificate that claims 20: verification refutes the bandwidth
# hypothesis, and no observer runs.
expect 0 "$bin/wg2-design-gains" --omega-max 60 --out gains60.json
awk '/"omega_max"/ { m = 1 } m && /60\.0/ { sub(/60\.0/, "20.0") } /\]/ { m = 0 } { print }' gains60.json > claims20.json
grep -A2 '"omega_max"' claims20.json | grep -q "20.0" || fail "could not edit the certificate"
expect 1 "$bin/wg2-replay" --cert claims20.json --log log.csv --out never.csv
grep -q "bandwidth" err.txt || { cat err.txt >&2; fail "refusal does not name the bandwidth hypothesis"; }
[ ! -e never.csv ] || fail "estimates written with a refused certificate"
expect 1 "$bin/wg2-simulate" --cert does-not-exist.json --out never.csv
grep -q "does-not-exist.json" err.txt || fail "missing certificate not named"
[ ! -e never.csv ] || fail "log written without a usable certificate"
expect 1 "$bin/wg2-simulate" --out log2.csv --trajectory zigzag
grep -q -- "--trajectory" err.txt || fail "bad --trajectory not named"
expect 1 "$bin/wg2-simulate" --out log2.csv --kp 1
grep -q "kp" err.txt || fail "bad --kp not named"
expect 1 "$bin/wg2-validate-model" --log missing.csv
expect 0 "$bin/wg2-validate-model" --log log.csv
grep -q "summary model_simplified joint1" out.txt || fail "validate-model summary"
# Issue 15: a model whose numbers overflow M, a state that overflows the dynamics, and a directory
# given as a file are refused by name, never printed as inf, nan or null.
sed 's/dh: {a: 0.05,/dh: {a: 1e300,/' "$(dirname "$0")/../../examples/wg2/wg2.yaml" > huge.yaml
grep -q "a: 1e300" huge.yaml || fail "could not edit the model"
expect 1 "$bin/wg2-model" check --model huge.yaml
grep -q "huge.yaml:[0-9]*: joints\[1\].dh.a: 1e+300 m exceeds the bound |x| <= 1000 m" err.txt ||
  fail "dh.a = 1e300 not refused by its bound: $(cat err.txt)"
grep -qi "inf\|nan" out.txt && fail "non-finite figures printed: $(cat out.txt)"
expect 1 "$bin/wg2-model" eval --q 0.1,-0.3 --dq 0.5,1e300
grep -q -- "--dq: the dynamics overflow at this state" err.txt || fail "dq = 1e300 not refused: $(cat err.txt)"
grep -q "null" out.txt && fail "null printed for an overflow: $(cat out.txt)"
mkdir -p adir
expect 1 "$bin/wg2-model" check --model adir
grep -q "adir: is a directory" err.txt || fail "a directory as the model: $(cat err.txt)"
expect 1 "$bin/wg2-validate-model" --log adir
grep -q "adir: is a directory" err.txt || fail "a directory as the log: $(cat err.txt)"
# Choosing the bandwidth on a log at rest: every row names the joints, and the recommendation is a
# wg2-design-gains line with one cap per joint.
expect 0 "$bin/wg2-simulate" --trajectory hold --duration 2 --torque-noise 0.002 --out rest.csv
expect 0 "$bin/wg2-tune-bandwidth" --log rest.csv --omega-grid 10,40 --noise-target 1 --plot tune.png
grep -q "    ps: noise rms" out.txt && grep -q "    fe: noise rms" out.txt || fail "tune-bandwidth: joints not named"
grep -q "recommended: wg2-design-gains --omega-max 40,40" out.txt || { cat out.txt >&2; fail "tune-bandwidth: no recommendation"; }
[ -s tune.png ] || fail "tune-bandwidth: no plot"
expect 1 "$bin/wg2-tune-bandwidth" --log rest.csv --noise-target 1,2,3
grep -q -- "--noise-target" err.txt || fail "tune-bandwidth: bad --noise-target not named"
echo "ok"
