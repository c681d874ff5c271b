#!/usr/bin/env python3
"""Design, simulate, replay in Python: gains certified by wg2-design-gains at omega_max 20 rad/s, a
24 s simulated WG2 session (wg2-simulate: the robot holds its position while the user pushes with
the torque profile of examples/interaction), and the recorded log replayed by the certified observer
from Python (wg2_ndo.Observer.estimate_log, bit for bit what wg2-replay computes). Prints the RMS
error of the interaction-torque estimate per joint against the simulation's truth, and plots the
estimate over the truth with matplotlib when it is installed.

    PYTHONPATH=build/release/python examples/python/design_simulate_replay.py [OUT_DIR] [--no-plot]

Writes OUT_DIR (default build/examples/python) /wg2-gains.json, log.csv and, with matplotlib,
interaction.png."""

import argparse
import math
import os
import subprocess
import sys

import wg2_ndo

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def run(*command):
    print("$", " ".join(command), flush=True)
    subprocess.run(command, check=True)


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out_dir", nargs="?", default=os.path.join(REPO, "build", "examples", "python"))
    parser.add_argument("--no-plot", action="store_true", help="skip the matplotlib figure")
    parser.add_argument("--check", type=float, metavar="PERCENT",
                        help="exit 1 when a joint's RMS error exceeds PERCENT of its peak (ctest)")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    gains = os.path.join(args.out_dir, "wg2-gains.json")
    log_path = os.path.join(args.out_dir, "log.csv")

    run(wg2_ndo.command("wg2-design-gains"), "--omega-max", "20", "--out", gains)
    run(wg2_ndo.command("wg2-simulate"), "--profile", os.path.join(REPO, "examples", "interaction",
                                                                  "profile.csv"),
        "--duration", "24", "--trajectory", "hold", "--torque-noise", "0.001", "--out", log_path)

    observer = wg2_ndo.Observer.from_files(None, gains)  # the certificate gate runs here
    log = wg2_ndo.read_log(log_path, observer.dof)
    estimates = observer.estimate_log(log_path)
    model = wg2_ndo.load_model()
    faults = sum(1 for s in estimates.status if s & wg2_ndo.FAULT_MASK)
    print(f"replayed {len(estimates.t)} samples at {observer.rate_hz:g} Hz in Python "
          f"({faults} faulty); model {model.name}, joints {', '.join(model.joint_names)}")
    truth = [log.extra[f"tau_int{j + 1}"] for j in range(observer.dof)]
    worst = 0.0
    for j, name in enumerate(model.joint_names):
        estimate = [row[j] for row in estimates.tau_int_hat]
        error = [e - t for e, t in zip(estimate, truth[j])]
        peak = max(abs(t) for t in truth[j])
        print(f"joint {j + 1} ({name}): tau_int rms error {rms(error):.5f} N*m "
              f"({100 * rms(error) / peak:.1f}% of the user's peak {peak:.4f} N*m)")
        worst = max(worst, 100 * rms(error) / peak)
    if args.check is not None and not worst <= args.check:
        print(f"error {worst:.1f}% above the --check bound {args.check:g}%", file=sys.stderr)
        return 1

    if args.no_plot:
        return 0
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib): no plot")
        return 0
    figure, axes = plt.subplots(observer.dof, 1, sharex=True, figsize=(9, 3 * observer.dof))
    for j, ax in enumerate(axes):
        ax.plot(estimates.t, [row[j] for row in estimates.tau_int_hat], lw=1.0,
                label="estimate (NDO, Python replay)")
        ax.plot(log.t, truth[j], lw=1.0, ls="--", color="k", label="applied (simulated truth)")
        ax.set_ylabel(f"tau_int {j + 1} [N*m]\n{model.joint_names[j]}")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1].set_xlabel("t [s]")
    figure.suptitle("Simulated WG2: interaction torque estimated from a replayed log")
    figure.tight_layout()
    png = os.path.join(args.out_dir, "interaction.png")
    figure.savefig(png + ".part", dpi=120, format="png")
    os.replace(png + ".part", png)  # never a half-written figure
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
