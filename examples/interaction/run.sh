#!/usr/bin/env bash
# Interaction: the simulated WG2 holds its position under PD control while the user applies torque
# steps (0-12 s) and a zero-mean 0.5 Hz sinusoid (12-24 s), profile.csv; the observer, with gains
# certified by wg2-design-gains at omega_max 20 rad/s and the friction model inside it (the spec's
# default), estimates the user's torque online. Plotted per joint: tau_int_hat against the truth;
# printed: RMS error per joint and the 10-90% rise time of every step.
#
#   examples/interaction/run.sh [OUT_DIR]   (default OUT_DIR: build/examples/interaction; binaries
#                                            from $WG2_BIN, default build/release/bin)
# Writes OUT_DIR/interaction.png, the certificate, the log, the estimates and summary.txt.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
bin="${WG2_BIN:-$repo/build/release/bin}"
out="${1:-$repo/build/examples/interaction}"
mkdir -p "$out"
{
  "$bin/wg2-design-gains" --omega-max 20 --out "$out/wg2-gains.json"
  "$bin/wg2-simulate" --cert "$out/wg2-gains.json" --profile "$here/profile.csv" --duration 24 \
    --trajectory hold --out "$out/log.csv" --estimates "$out/estimates.csv" --plot "$out/interaction.png"
} | tee "$out/summary.txt"
