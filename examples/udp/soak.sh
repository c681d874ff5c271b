#!/usr/bin/env bash
# UDP bridge soak run: wg2-observer-udp serves the certified WG2 observer on loopback while
# wg2-udp-soak plays the robot's controller, sending simulated WG2 joint states at 1 kHz on an absolute
# schedule for DURATION seconds (default 60) and timing every answer. Reports the round-trip time
# p50/p99/max and the deadline misses (answers later than 1 ms, or none), then stops the bridge with
# SIGINT and shows its final statistics line. A measurement, not a test (it is not run by ctest).
#
#   examples/udp/soak.sh [OUT_DIR] [DURATION]   (default OUT_DIR: build/examples/udp; binaries from
#                                                $WG2_BIN, default build/release/bin; port $WG2_PORT,
#                                                default 47123; $WG2_RT=PRIO asks for SCHED_FIFO)
# Writes OUT_DIR/wg2-gains.json, bridge.log, stats.jsonl and soak.txt.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
bin="${WG2_BIN:-$repo/build/release/bin}"
out="${1:-$repo/build/examples/udp}"
duration="${2:-60}"
port="${WG2_PORT:-47123}"
rt=()
if [[ -n "${WG2_RT:-}" ]]; then rt=(--realtime "$WG2_RT"); fi
mkdir -p "$out"
rm -f "$out/stats.jsonl"
"$bin/wg2-design-gains" --omega-max 20 --out "$out/wg2-gains.json" > "$out/design.txt"
"$bin/wg2-observer-udp" --cert "$out/wg2-gains.json" --listen "127.0.0.1:$port" \
  --stats "$out/stats.jsonl" "${rt[@]}" 2> "$out/bridge.log" &
bridge=$!
trap 'kill "$bridge" 2>/dev/null || true' EXIT
# Wait until the bridge has verified its certificate and bound its port.
for _ in $(seq 1 200); do
  grep -q "listening on" "$out/bridge.log" 2>/dev/null && break
  kill -0 "$bridge" 2>/dev/null || { cat "$out/bridge.log"; exit 1; }
  sleep 0.05
done
"$bin/wg2-udp-soak" --connect "127.0.0.1:$port" --duration "$duration" "${rt[@]}" | tee "$out/soak.txt"
kill -INT "$bridge"
wait "$bridge"
trap - EXIT
echo "bridge: $(tail -n 1 "$out/stats.jsonl")"
tail -n 1 "$out/bridge.log"
