"""How much passive force a contracture costs over a walk: per anatomical
muscle of a model (the shipped one by default), the largest passive tendon force (zero
activation, at rest velocity, as a fraction of f_max) over the poses of a
recorded walk, with the muscle's contracture set to each of a list of values
(the other muscles healthy). The paper (Park et al. 2022, §5) bounds its
contracture domain "based on the magnitude of passive force"; this is the
measurement that bound rests on.

    gaitnet-passive-contracture RUN [--model FILE] [--muscles soleus gastrocnemius ...] [--every 3] [--markdown]

RUN is a run folder of the model (`gaitnet simulate ... --out RUN`): its
`trajectory.csv` gives the poses. `--model` measures another model file of
the same skeleton (e.g. a candidate with another passive cap) on them. A muscle is every unit whose name,
without its side prefix and line number, starts with the given name; the
left side's units are measured (the right mirrors them).
"""
import argparse
import csv
from pathlib import Path

import numpy as np

import gaitnet

CONTRACTURES = (1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.65)
MUSCLES = (
    "soleus",
    "gastrocnemius",
    "tibialis_anterior",
    "tibialis_posterior",
    "peroneus",
    "vastus",
    "rectus_femoris",
    "semimembranosus",
    "semitendinosus",
    "biceps_femoris",
    "psoas",
    "iliacus",
    "gluteus_medius",
    "adductor",
)
TRAJECTORY_FIRST_Q_COLUMN = 3  # time, phase, cycle, then q


def poses(run, every):
    """The configurations of every `every`-th frame of RUN/trajectory.csv."""
    path = Path(run) / "trajectory.csv"
    if not path.is_file():
        raise SystemExit(f"{path}: no trajectory.csv (a run folder of `gaitnet simulate`)")
    with open(path) as f:
        rows = list(csv.reader(f))[1:]
    if not rows:
        raise SystemExit(f"{path}: no frames")
    return np.array(rows, dtype=float)[::every, TRAJECTORY_FIRST_Q_COLUMN:]


def left_units(names, muscle):
    """Indices of the left units of `muscle` (name prefix after `L_`)."""
    return [i for i, n in enumerate(names) if n.startswith("L_") and n[2:].startswith(muscle)]


def worst_passive(model, muscles, qs, units, contracture):
    """The largest passive force over `qs` of each of `units`, / f_max, at that contracture."""
    n = len(muscles.names)
    c = np.ones(n)
    c[units] = contracture
    muscles.set_conditions(contracture=c)
    worst = np.zeros(len(units))
    zero_v, zero_a = np.zeros(model.nv), np.zeros(n)
    for q in qs:
        worst = np.maximum(worst, muscles.update(q, zero_v, zero_a)["forces"][units])
    muscles.set_conditions(contracture=np.ones(n))
    return worst / muscles.f_max[units]


def table(run, names, every, model_file=None):
    model, muscles = gaitnet.load_musculoskeletal(model_file)
    qs = poses(run, every)
    if qs.shape[1] != model.nq:
        raise SystemExit(f"{run}/trajectory.csv: its configurations are not the model's ({model.nq} entries)")
    rows = []
    for muscle in names:
        units = left_units(muscles.names, muscle)
        if not units:
            raise SystemExit(f"--muscles: no unit of the model is named L_{muscle}*")
        rows.append((muscle, len(units), [worst_passive(model, muscles, qs, units, c).max() for c in CONTRACTURES]))
    return len(qs), rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="run folder of the model")
    parser.add_argument("--model", help="model file (default: the shipped model)")
    parser.add_argument("--muscles", nargs="+", default=list(MUSCLES))
    parser.add_argument("--every", type=int, default=3, help="use every n-th frame (default 3)")
    parser.add_argument("--markdown", action="store_true")
    args = parser.parse_args(argv)
    if args.every < 1:
        raise SystemExit(f"--every: {args.every} is not a positive frame count")
    n_poses, rows = table(args.run, args.muscles, args.every, args.model)
    header = ["muscle (left units)"] + [f"{c:.2f}" for c in CONTRACTURES]
    lines = [f"{m} ({k})" for m, k, _ in rows]
    values = [[f"{v:.2f}" for v in w] for _, _, w in rows]
    if args.markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + " --- |" * len(header))
        for name, v in zip(lines, values):
            print("| " + " | ".join([name] + v) + " |")
    else:
        print(f"largest passive force / f_max over {n_poses} poses of {args.run}, per contracture:")
        print("  ".join(header))
        for name, v in zip(lines, values):
            print("  ".join([name] + v))


if __name__ == "__main__":
    main()
