#!/usr/bin/env bash
# Paper Figure 5: the motor torque recorded while the simulated WG2 tracks sinusoids under PD control
# (no user torque; encoder quantization, filtered velocity, unmodelled viscous friction), against the
# torque the dynamic model predicts plus the original (eqs 10-11) and the simplified (eqs 12-13)
# friction models, with the RMS difference per joint.
#
#   examples/fig5/run.sh [OUT_DIR]      (default OUT_DIR: build/examples/fig5; binaries from
#                                        $WG2_BIN, default build/release/bin)
# Writes OUT_DIR/fig5.png, the log, the predicted torques and summary.txt.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${WG2_BIN:-$repo/build/release/bin}"
out="${1:-$repo/build/examples/fig5}"
mkdir -p "$out"
{
  "$bin/wg2-simulate" --duration 20 --trajectory sinusoid --out "$out/log.csv"
  "$bin/wg2-validate-model" --log "$out/log.csv" --out "$out/model_torque.csv" --plot "$out/fig5.png"
} | tee "$out/summary.txt"
