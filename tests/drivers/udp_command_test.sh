#!/usr/bin/env bash
# wg2-observer-udp as a user runs it (ctest, tests/drivers): refusals with exit 1 and a message naming
# the problem; a served run on loopback fed by wg2-udp-soak, stopped by SIGTERM, with exit 0, a final
# statistics line in --stats and every state answered; and a stray sender counted as wrong_peer
# with --peer. Assertions are on counts only, never on times.
#   udp_command_test.sh BIN_DIR WORK_DIR
set -uo pipefail
show_on_failure=bridge.log  # the served bridge's stderr
. "$(dirname "$0")/../testing/command_checks.sh" "$1" "$2"
expect 0 "$bin/wg2-design-gains" --omega-max 20 --out gains.json
expect 1 "$bin/wg2-observer-udp" --cert gains.json --listen 127.0.0.1:notaport
grep -q -- "--listen" err.txt || fail "bad --listen not named"
expect 1 "$bin/wg2-observer-udp" --cert gains.json --peer nosuchhost.invalid:5000
grep -q -- "--peer" err.txt || fail "bad --peer not named"
sed 's/"rate_hz": 1000.0/"rate_hz": 10.0/' gains.json > gains10.json
expect 1 "$bin/wg2-observer-udp" --cert gains10.json
grep -q "discrete" err.txt || fail "refused certificate: hypothesis not named"
expect 1 "$bin/wg2-observer-udp" --cert missing.json
grep -q "missing.json" err.txt || fail "missing certificate not named"
# Numbers in options (issue 15): refused with exit 1 naming the option, not served (--duration nan
# or 0 once ran forever; --realtime 0 was accepted though the range is 1-99).
refuse "--duration: 'nan' is not a decimal number" "$bin/wg2-observer-udp" --cert gains.json --duration nan
refuse "--duration: must be in (0, 1000000000], got 0" "$bin/wg2-observer-udp" --cert gains.json --duration 0
refuse "--duration: must be in (0, 1000000000], got -1" "$bin/wg2-observer-udp" --cert gains.json --duration -1
refuse "--duration: must be in (0, 1000000000], got 1e300" "$bin/wg2-observer-udp" --cert gains.json --duration 1e300
# A usage error names the command, as its other errors do.
grep -qF "wg2-observer-udp: --duration: must be in" err.txt || fail "the usage error does not name the command"
refuse "--realtime: must be in [1, 99], got 0" "$bin/wg2-observer-udp" --cert gains.json --realtime 0
refuse "--realtime: must be in [1, 99], got 100" "$bin/wg2-observer-udp" --cert gains.json --realtime 100
refuse "--timeout-ms: 'nan' is not a decimal number" "$bin/wg2-observer-udp" --cert gains.json --timeout-ms nan
refuse "--stats-interval: must be > 0, got 0" "$bin/wg2-observer-udp" --cert gains.json --stats-interval 0
refuse "--verify-budget: must be > 0, got 0" "$bin/wg2-observer-udp" --cert gains.json --verify-budget 0
refuse "--verify-budget: 'inf' is not a decimal number" "$bin/wg2-observer-udp" --cert gains.json --verify-budget inf
refuse "--stats: must not be empty" "$bin/wg2-observer-udp" --cert gains.json --stats ""
refuse "--listen: port ' 80' is not a number in 0..65535" "$bin/wg2-observer-udp" --cert gains.json --listen "127.0.0.1: 80"
refuse "/dev/zero: is not a regular file (a device or a socket), not a certificate" \
  "$bin/wg2-observer-udp" --cert /dev/zero
# The soak client: a rate whose buffers would not fit (1e9 Hz once aborted with bad_alloc), one whose
# period outlasts the run (1e-9 Hz once ignored --duration), and the other numbers.
refuse "--rate: must be in (0, 100000], got 1e9" "$bin/wg2-udp-soak" --rate 1e9
refuse "--rate: the period 1/rate = 1e+09 s exceeds --duration 60 s" "$bin/wg2-udp-soak" --rate 1e-9
refuse "--rate: must be in (0, 100000], got 0" "$bin/wg2-udp-soak" --rate 0
refuse "--duration: --duration * --rate gives 4e+06 states, more than 3.6e+06" "$bin/wg2-udp-soak" --duration 4000
refuse "--duration: 'nan' is not a decimal number" "$bin/wg2-udp-soak" --duration nan
refuse "--duration: must be in (0, 1000000], got 1e7" "$bin/wg2-udp-soak" --duration 1e7 --rate 0.1
refuse "--deadline-ms: must be > 0, got 0" "$bin/wg2-udp-soak" --deadline-ms 0
refuse "--realtime: must be in [1, 99], got 0" "$bin/wg2-udp-soak" --realtime 0
refuse "--connect: port '0x50' is not a number in 1..65535" "$bin/wg2-udp-soak" --connect 127.0.0.1:0x50

# Serve on a free port, read it from the start line, feed 1 s at 1 kHz (1001 states), stop with SIGTERM.
pid=
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null' EXIT  # a failed check leaves no bridge running
serve() {  # serve ARGS...: starts the bridge in the background, sets $pid and $port
  rm -f bridge.log
  "$bin/wg2-observer-udp" --cert gains.json --listen 127.0.0.1:0 "$@" 2> bridge.log &
  pid=$!
  for _ in $(seq 1 600); do
    port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' bridge.log)
    [ -n "$port" ] && return 0
    kill -0 "$pid" 2>/dev/null || fail "the bridge did not start"
    sleep 0.1
  done
  fail "the bridge did not report its port"
}
stop() {
  kill -TERM "$pid"
  wait "$pid"
  local code=$?
  pid=
  [ "$code" -eq 0 ] || fail "exit $code after SIGTERM (expected 0)"
}
# --verify-budget beyond the 64-bit nanosecond clock (9.2e9 s) once refused this valid certificate.
serve --stats stats.jsonl --timeout-ms 5000 --verify-budget 1e10
expect 0 "$bin/wg2-udp-soak" --connect "127.0.0.1:$port" --duration 1
grep -q '"sent":1001,"answered":1001,"unanswered":0' out.txt || { cat out.txt >&2; fail "not every state answered"; }
stop
last=$(tail -n 1 stats.jsonl)
echo "$last" | grep -q '"final_t_s"' || fail "no final statistics line: $last"
echo "$last" | grep -q '"received":1001,"answered":1001' || fail "final counts: $last"
echo "$last" | grep -q '"streams":1' || fail "final counts: $last"
grep -q "locked in" bridge.log || fail "the locked-in peer was not logged"

# With --peer set to another port of loopback, the soak client is a stray sender: nothing answered,
# which the client reports as an error (issue 15: it printed "RTT p50 0.0 us" and exited 0).
serve --peer 127.0.0.1:9 --stats stats2.jsonl
expect 1 "$bin/wg2-udp-soak" --connect "127.0.0.1:$port" --duration 0.2
grep -q -- "--connect: no answer came from 127.0.0.1:$port to any of the 201 states" err.txt ||
  fail "a soak without answers not reported: $(cat err.txt)"
grep -q "RTT" out.txt && fail "round-trip figures printed without answers: $(cat out.txt)"
stop
tail -n 1 stats2.jsonl | grep -q '"wrong_peer":201' || fail "stray datagrams not counted: $(tail -n 1 stats2.jsonl)"
# The same port with nothing listening any more.
expect 1 "$bin/wg2-udp-soak" --connect "127.0.0.1:$port" --duration 0.1
grep -q -- "--connect: no answer came" err.txt || fail "a soak against no listener not reported: $(cat err.txt)"
echo "udp command test: ok"
