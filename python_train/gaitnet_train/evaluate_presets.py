"""Judges a policy on the pathology presets (paper §6.1) as users see it:
``gaitnet simulate --preset NAME`` from start phases 0.0, 0.1, ..., then one
table: how many runs walked the whole time, the shortest time up, the
report's clinical signatures of the run from phase 0.1 (the ones each
preset is known by, left / right, with the healthy norm's mean beside them)
and whether the preset's published signature (``CRITERIA``) shows.

    gaitnet-evaluate-presets --policy assets/policies/gaitnet/csn.json [--coordinator network]
        [--presets foot_drop,equinus] [--phases 10] [--seconds 10] [--json out.json]

Needs the release build of the ``gaitnet`` command (``cargo build --release -p gaitnet-cli``).
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

from gaitnet_train.evaluate import require_gaitnet, add_controller_arguments, run_phase

#: The paper's eleven presets (§6.1), with the signatures each is known by (docs/gait-report.md).
PRESETS = {
    "healthy": ["min_stance_knee_flexion", "peak_swing_knee_flexion"],
    "foot_drop": ["mean_ankle_dorsiflexion_0_10", "mid_swing_ankle_dorsiflexion"],
    "equinus": ["peak_stance_dorsiflexion"],
    "lumbar_hyperlordosis": ["max_anterior_pelvic_tilt", "peak_stance_hip_extension"],
    "stiff_knee": ["peak_swing_knee_flexion"],
    "crouch": ["min_stance_knee_flexion"],
    "trendelenburg": ["pelvic_obliquity_range", "single_stance_pelvic_obliquity", "single_stance_trunk_lateral_lean"],
    "waddling": ["trunk_lateral_lean_range"],
    "leg_length_4cm": ["stance"],
    "leg_length_8cm": ["stance"],
    "leg_length_8cm_insole": ["stance"],
}


def values(run, name):
    """The (left, right) values of signature ``name`` in the run's report, or None."""
    by = {(s["name"], s["side"]): s["value"] for s in run.get("signatures", [])}
    left, right = by.get((name, "left")), by.get((name, "right"))
    return None if left is None or right is None else (left, right)


def first_strike(run):
    """Per side, the part of the foot that struck first most often (heel, midfoot, forefoot), or None."""
    strike = run.get("foot_strike")
    if not strike:
        return None
    return [max(("heel", "midfoot", "forefoot"), key=lambda part: f.get(part, 0)) for f in strike]


def stance_long_minus_short(run):
    """Stance % of the long (right) leg minus the short (left) one's: the presets shorten the left leg."""
    s = values(run, "stance")
    return None if s is None else s[1] - s[0]


def _either(v, test):
    return v is not None and (test(v[0]) or test(v[1]))


def _both(v, test):
    return v is not None and test(v[0]) and test(v[1])


#: The published signature of each preset, as a test on the phase-0.1 run (and the healthy run
#: for the criteria relative to healthy) and the text of the criterion with its source. Values are
#: the literature's and are not fitted to the model.
CRITERIA = {
    "foot_drop": ("mean ankle over 0-10 % < -5.8° or mid-swing ankle < -5.8° (patients -10.4 ± 5.7°, controls -2.4 ± 1.5°)",
                  lambda r, h: _either(values(r, "mean_ankle_dorsiflexion_0_10"), lambda x: x < -5.8)
                  or _either(values(r, "mid_swing_ankle_dorsiflexion"), lambda x: x < -5.8)),
    "equinus": ("peak stance dorsiflexion < 0° and the forefoot strikes first",
                lambda r, h: _either(values(r, "peak_stance_dorsiflexion"), lambda x: x < 0.0)
                and "forefoot" in (first_strike(r) or [])),
    "lumbar_hyperlordosis": ("max anterior pelvic tilt ≥ healthy + 5° and peak stance hip extension ≤ healthy - 5° (Choi et al. 2011)",
                             lambda r, h: None not in (values(r, "max_anterior_pelvic_tilt"), values(h, "max_anterior_pelvic_tilt"))
                             and max(values(r, "max_anterior_pelvic_tilt")) >= max(values(h, "max_anterior_pelvic_tilt")) + 5.0
                             and None not in (values(r, "peak_stance_hip_extension"), values(h, "peak_stance_hip_extension"))
                             and min(values(r, "peak_stance_hip_extension")) <= min(values(h, "peak_stance_hip_extension")) - 5.0),
    "stiff_knee": ("peak swing knee flexion < 40° (Chantraine et al. 2022)",
                   lambda r, h: _either(values(r, "peak_swing_knee_flexion"), lambda x: x < 40.0)),
    "crouch": ("knee flexion > 19° throughout stance",
               lambda r, h: _either(values(r, "min_stance_knee_flexion"), lambda x: x > 19.0)),
    "trendelenburg": ("pelvic obliquity range > 12.4°, the pelvis dropping on the right (the side opposite the weak left abductors) "
                      "during the left single stance and the trunk leaning to the left then",
                      lambda r, h: _either(values(r, "pelvic_obliquity_range"), lambda x: x > 12.4)
                      and (values(r, "single_stance_pelvic_obliquity") or (0.0, 0.0))[0] > 0.0
                      and (values(r, "single_stance_trunk_lateral_lean") or (0.0, 0.0))[0] > 0.0),
    "waddling": ("trunk lateral lean range (lab) > 6.1° on both sides (healthy 3.3 ± 1.4°, Chung et al. 2010)",
                 lambda r, h: _both(values(r, "trunk_lateral_lean_range"), lambda x: x > 6.1)),
    "leg_length_4cm": ("the long leg's stance is longer",
                       lambda r, h: (stance_long_minus_short(r) or 0.0) > 0.0),
    "leg_length_8cm": ("the long leg's stance is longer by 5-20 % of the cycle",
                       lambda r, h: 5.0 <= (stance_long_minus_short(r) or 0.0) <= 20.0),
    "leg_length_8cm_insole": ("stance difference < 3 % of the cycle",
                              lambda r, h: stance_long_minus_short(r) is not None and abs(stance_long_minus_short(r)) < 3.0),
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


def joint_trajectories(path):
    """Per joint of a run's trajectory.csv (the pelvis's translation left out), its rows over time:
    a quaternion (x, y, z, w) for a ball or free joint, a one-element angle (rad) for a hinge."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    joints = {}
    for i, name in enumerate(header):
        body, _, coord = name.partition(".")
        if coord in ("qx", "qy", "qz", "qw", "angle"):
            joints.setdefault(body, []).append(i)
    return {body: [[r[i] for i in idx] for r in data] for body, idx in joints.items()}


def joint_angle_rms(a, b):
    """RMS over time of the angle between two runs' joint rotations, per joint (°), over their common frames."""
    out = {}
    for body in a:
        n = min(len(a[body]), len(b[body]))
        sq = []
        for x, y in zip(a[body][:n], b[body][:n]):
            if len(x) == 1:
                d = x[0] - y[0]
            else:
                d = 2.0 * math.acos(min(1.0, abs(sum(u * v for u, v in zip(x, y)))))
            sq.append(math.degrees(d) ** 2)
        out[body] = math.sqrt(sum(sq) / len(sq)) if sq else float("nan")
    return out


def base_preservation(args, base_policy):
    """Healthy, phase 0.1: the policy's joint angles against ``base_policy``'s (paper §6.2), RMS per joint, °."""
    runs = {}
    for key, policy in (("policy", args.policy), ("base", base_policy)):
        out = Path(args.out) / f"preservation_{key}"
        run_phase(argparse.Namespace(**{**vars(args), "policy": policy}), 0.1, out, ["--preset", "healthy"])
        runs[key] = joint_trajectories(out / "trajectory.csv")
    return joint_angle_rms(runs["policy"], runs["base"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_controller_arguments(ap)
    ap.add_argument("--presets", help="comma-separated preset names (default: healthy and the paper's eleven)")
    ap.add_argument("--phases", type=int, default=10, help="start phases 0, 1/N, ... (default 10)")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--out", default="/tmp/gaitnet_preset_eval")
    ap.add_argument("--json", help="write the table as JSON here")
    ap.add_argument("--base", help="the base's manifest: also compare the policy's healthy joint angles with the base's (§6.2)")
    a = ap.parse_args()
    require_gaitnet()
    names = a.presets.split(",") if a.presets else list(PRESETS)
    unknown = [n for n in names if n not in PRESETS]
    if unknown:
        sys.exit(f"--presets: unknown {unknown} (known: {', '.join(PRESETS)})")
    table = []
    healthy = run_phase(a, 0.1, Path(a.out) / "healthy_0.1", ["--preset", "healthy"])
    print("preset                  walked  shortest up  signature  signatures from phase 0.1")
    for name in names:
        runs = [run_phase(a, p / a.phases, Path(a.out) / name / f"phase_{p}", ["--preset", name]) for p in range(a.phases)]
        walked = sum(1 for r in runs if r.get("ended_by") == "horizon")
        shortest = min((r.get("simulated_s", 0.0) for r in runs), default=0.0)
        at_01 = next((r for r in runs if abs(r["phase"] - 0.1) < 1e-9), None) or run_phase(a, 0.1, Path(a.out) / name / "phase_0.1", ["--preset", name])
        criterion = CRITERIA.get(name)
        shows = None if criterion is None or at_01.get("ended_by") != "horizon" else bool(criterion[1](at_01, healthy))
        mark = {None: "-", True: "shows", False: "absent"}[shows]
        print(f"{name:22s}  {walked:2d}/{len(runs):<3d}  {shortest:7.2f} s    {mark:9s}  {signature_text(at_01, PRESETS[name])}", flush=True)
        table.append({"preset": name, "walked": walked, "phases": len(runs), "signature": criterion[0] if criterion else None,
                      "signature_shows": shows, "at_phase_0.1": at_01, "runs": runs})
    preservation = None
    if a.base:
        per_joint = base_preservation(a, a.base)
        overall = math.sqrt(sum(v * v for v in per_joint.values()) / len(per_joint))
        worst = max(per_joint, key=per_joint.get)
        preservation = {"overall_rms_deg": overall, "worst_joint": worst, "worst_rms_deg": per_joint[worst], "per_joint_rms_deg": per_joint}
        print(f"healthy beside the base (phase 0.1): joint angles {overall:.3f}° RMS over all joints, worst {worst} {per_joint[worst]:.3f}°")
    if a.json:
        Path(a.json).write_text(json.dumps({"presets": table, "base_preservation": preservation}, indent=2) + "\n")


if __name__ == "__main__":
    main()
