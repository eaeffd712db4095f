"""Judges a policy on the pathology presets (paper §6.1) as users see it:
``gaitnet simulate --preset NAME`` from start phases 0.0, 0.1, ..., then one
table: how many runs walked the whole time, the shortest time up, and the
report's clinical signatures of the run from phase 0.1 (the ones each
preset is known by, left / right, with the healthy norm's mean beside them).

    gaitnet-evaluate-presets --policy assets/policies/gaitnet/csn.json [--coordinator network]
        [--presets foot_drop,equinus] [--phases 10] [--seconds 10] [--json out.json]

Needs the release build of the ``gaitnet`` command (``cargo build --release -p gaitnet-cli``).
"""
import argparse
import json
import sys
from pathlib import Path

from gaitnet_train.evaluate import GAITNET, add_controller_arguments, run_phase

#: The paper's eleven presets (§6.1), with the signatures each is known by (docs/gait-report.md).
PRESETS = {
    "healthy": ["min_stance_knee_flexion", "peak_swing_knee_flexion"],
    "foot_drop": ["mean_ankle_dorsiflexion_0_10", "mid_swing_ankle_dorsiflexion"],
    "equinus": ["peak_stance_dorsiflexion"],
    "lumbar_hyperlordosis": ["max_anterior_pelvic_tilt", "peak_stance_hip_extension"],
    "stiff_knee": ["peak_swing_knee_flexion"],
    "crouch": ["min_stance_knee_flexion"],
    "trendelenburg": ["pelvic_obliquity_range", "trunk_lateral_lean_range"],
    "waddling": ["trunk_lateral_lean_range"],
    "leg_length_4cm": ["stance"],
    "leg_length_8cm": ["stance"],
    "leg_length_8cm_insole": ["stance"],
}


def signature_text(run, names):
    """``name left / right (norm mean)`` for each of ``names`` in the run's report."""
    by = {(s["name"], s["side"]): s for s in run.get("signatures", [])}
    parts = []
    for n in names:
        left, right = by.get((n, "left")), by.get((n, "right"))
        if not (left and right):
            parts.append(f"{n}: -")
            continue
        norm = left["norm"][0] if left.get("norm") else None
        parts.append(f"{n} {left['value']:.1f} / {right['value']:.1f}" + (f" (norm {norm:.1f})" if norm is not None else ""))
    strike = run.get("foot_strike")
    if strike:
        first = lambda f: max(("heel", "midfoot", "forefoot"), key=lambda part: f.get(part, 0))
        parts.append("strikes " + " / ".join(f"{first(f)} {f.get(first(f), 0)}" for f in strike))
    return "; ".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_controller_arguments(ap)
    ap.add_argument("--presets", help="comma-separated preset names (default: healthy and the paper's eleven)")
    ap.add_argument("--phases", type=int, default=10, help="start phases 0, 1/N, ... (default 10)")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--out", default="/tmp/gaitnet_preset_eval")
    ap.add_argument("--json", help="write the table as JSON here")
    a = ap.parse_args()
    if not GAITNET.exists():
        sys.exit(f"{GAITNET} not found: cargo build --release -p gaitnet-cli")
    names = a.presets.split(",") if a.presets else list(PRESETS)
    unknown = [n for n in names if n not in PRESETS]
    if unknown:
        sys.exit(f"--presets: unknown {unknown} (known: {', '.join(PRESETS)})")
    table = []
    print(f"preset                  walked  shortest up  signatures from phase 0.1")
    for name in names:
        runs = [run_phase(a, p / a.phases, Path(a.out) / name / f"phase_{p}", ["--preset", name]) for p in range(a.phases)]
        walked = sum(1 for r in runs if r.get("ended_by") == "horizon")
        shortest = min((r.get("simulated_s", 0.0) for r in runs), default=0.0)
        at_01 = next((r for r in runs if abs(r["phase"] - 0.1) < 1e-9), runs[0])
        print(f"{name:22s}  {walked:2d}/{len(runs):<3d}  {shortest:7.2f} s    {signature_text(at_01, PRESETS[name])}", flush=True)
        table.append({"preset": name, "walked": walked, "phases": len(runs), "runs": runs})
    if a.json:
        Path(a.json).write_text(json.dumps({"presets": table}, indent=2) + "\n")


if __name__ == "__main__":
    main()
