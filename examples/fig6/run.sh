#!/usr/bin/env bash
# Paper Figure 6: the NDO's estimate of the disturbance against the friction model while the user
# applies nothing, so that friction is the only disturbance. The simulated WG2 tracks the paper-like
# sinusoids (wg2-simulate); the log is replayed through the observer with gains certified by
# wg2-design-gains (omega_max 20 rad/s), with the friction model added after the observer as in the
# paper, once with the original (eqs 10-11) and once with the simplified (eqs 12-13) friction model.
# Plotted per joint: -tau_d_hat (the friction the observer sees), tau_fri_hat(dq) and the simulation's
# true friction (the log's tau_fri columns), a joint's two panels on one y-range.
#
#   examples/fig6/run.sh [OUT_DIR]      (default OUT_DIR: build/examples/fig6; binaries from
#                                        $WG2_BIN, default build/release/bin)
# Writes OUT_DIR/fig6.png, the certificate, the log, both estimate files and summary.txt.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
bin="${WG2_BIN:-$repo/build/release/bin}"
out="${1:-$repo/build/examples/fig6}"
mkdir -p "$out"
{
  "$bin/wg2-design-gains" --omega-max 20 --out "$out/wg2-gains.json"
  "$bin/wg2-simulate" --duration 20 --trajectory sinusoid --out "$out/log.csv"
  for form in original simplified; do
    echo "== friction model: $form, added after the observer (paper)"
    "$bin/wg2-replay" --cert "$out/wg2-gains.json" --log "$out/log.csv" --out "$out/estimates_$form.csv" \
      --friction-form "$form" --friction-placement after
  done
} | tee "$out/summary.txt"
gnuplot -e "log='$out/log.csv'; original='$out/estimates_original.csv'; simplified='$out/estimates_simplified.csv'; output_file='$out/fig6.png'" \
  "$here/fig6.gp"
echo "wrote $out/fig6.png" | tee -a "$out/summary.txt"
