"""Plots a run's learning curve from its progress.csv: mean episode length
and return against samples.

    gaitnet-plot runs/torque_pi0 [runs/muscle_pi0 ...] --out curve.png
"""
import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(run):
    with open(Path(run) / "progress.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    col = lambda k: [float(r[k]) if r[k] not in ("", "nan") else float("nan") for r in rows]
    return col("samples"), col("episode_length_mean"), col("episode_return_mean")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    for run in a.runs:
        s, length, ret = read(run)
        ax1.plot(s, [x / 30.0 for x in length], label=Path(run).name)
        ax2.plot(s, ret, label=Path(run).name)
    ax1.set(xlabel="samples (control steps)", ylabel="mean episode length, s (30 Hz steps / 30)", title="Episode length")
    ax2.set(xlabel="samples (control steps)", ylabel="mean episode return", title="Episode return")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
