"""Judges a policy as users see it: ``gaitnet simulate`` from ten start
phases (0.0, 0.1, ..., 0.9) with the gait report, then one table: how each
run ended, how long it stayed up, and the report's speed, cadence and
left/right step-length symmetry index and Gait Profile Score, the speed and
cadence against those of the run's reference gait (``summary.json``).

    gaitnet-evaluate --policy runs/torque_walk/onnx/csn.json [--torque | --coordinator network] [--seconds 10]
        [--out /tmp/eval] [--json summary.json] [--conditions FILE]

Needs the release build of the ``gaitnet`` command (``cargo build --release -p gaitnet-cli``).
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GAITNET = ROOT / "target" / "release" / "gaitnet"

def require_gaitnet():
    """Exits with how to build it when the release ``gaitnet`` command is missing."""
    if not GAITNET.exists():
        sys.exit(f"{GAITNET} not found: cargo build --release -p gaitnet-cli")


def row(report, name):
    rows = {r["name"]: r for r in report["spatiotemporal"]["rows"]}
    return rows.get(name)


def add_controller_arguments(ap):
    """The options that choose the model and the controller: ``--model``, ``--policy``, ``--torque``, ``--coordinator``."""
    ap.add_argument("--model", help="musculoskeletal model file (default: the shipped model)")
    ap.add_argument("--policy", help="CSN manifest (default: zero action; give the shipped one explicitly)")
    ap.add_argument("--torque", action="store_true", help="torque mode")
    ap.add_argument("--coordinator", choices=["qp", "network"], help="muscle coordinator (default: the exact QP)")


def controller_flags(args):
    """The ``gaitnet simulate`` flags of those options."""
    flags = ["--model", str(args.model)] if args.model else []
    flags += ["--policy", str(args.policy)] if args.policy else ["--no-policy"]
    if args.torque:
        flags.append("--torque")
    if args.coordinator:
        flags += ["--coordinator", args.coordinator]
    return flags


def run_phase(args, phase, out, conditions=()):
    """``gaitnet simulate`` from ``phase`` with the report, under the
    conditions flags ``conditions`` (e.g. ``["--preset", "crouch"]``); the
    run's result, with the report's signatures when it has them."""
    cmd = [str(GAITNET), "simulate", "--seconds", str(args.seconds), "--phase", f"{phase:.1f}", "--out", str(out), "--report"]
    cmd += controller_flags(args) + list(conditions)
    done = subprocess.run(cmd, capture_output=True, text=True)
    summary = json.loads((out / "summary.json").read_text()) if (out / "summary.json").exists() else None
    result = {"phase": phase, "exit_code": done.returncode}
    if summary is None:
        result["error"] = done.stderr.strip()[-400:]
        return result
    result.update(ended_by=summary["ended_by"], simulated_s=summary["simulated_s"],
                  reference_speed=summary["reference"]["speed_m_s"], reference_cadence=summary["reference"]["cadence_steps_per_min"])
    report_file = out / "report" / "report.json"
    if report_file.exists():
        report = json.loads(report_file.read_text())
        for key, name in (("speed", "speed"), ("cadence", "cadence")):
            r = row(report, name)
            result[key] = r["both"]["mean"] if r and r.get("both") else None
        step = row(report, "step_length")
        result["step_symmetry_index"] = step.get("symmetry_index") if step else None
        result["gait_profile_score"] = report["gps"]["overall"] if report.get("gps") else None
        result["signatures"] = report.get("signatures", [])
        result["foot_strike"] = report.get("foot_strike")
    else:
        result["report_error"] = done.stderr.strip()[-400:]
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_controller_arguments(ap)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--conditions", help="conditions file for gaitnet simulate")
    ap.add_argument("--out", default="/tmp/gaitnet_eval")
    ap.add_argument("--json", help="write the table as JSON here")
    a = ap.parse_args()
    require_gaitnet()
    conditions = ["--conditions", str(a.conditions)] if a.conditions else []
    results = [run_phase(a, p / 10, Path(a.out) / f"phase_{p}", conditions) for p in range(10)]
    print("each run against the reference gait of its conditions (summary.json: reference)")
    print("phase  stayed up  ended by                          speed (of ref)   cadence (of ref)  step SI %  GPS °")
    fmt = lambda v, ref: f"{v:.3f} ({v / ref:5.1%})" if v is not None else "   -          "
    for r in results:
        if "error" in r:
            print(f"{r['phase']:.1f}    error: {r['error']}")
            continue
        si, gps = r.get("step_symmetry_index"), r.get("gait_profile_score")
        print(f"{r['phase']:.1f}    {r['simulated_s']:6.2f} s  {r['ended_by'][:32]:32s}  {fmt(r.get('speed'), r['reference_speed']):15s}  {fmt(r.get('cadence'), r['reference_cadence']):16s}  "
              f"{'-' if si is None else f'{si:5.1f}':9s}  {'-' if gps is None else f'{gps:.2f}'}")
    if a.json:
        Path(a.json).write_text(json.dumps({"runs": results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
