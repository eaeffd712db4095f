"""Judges a policy over its training domain as users see it: ``gaitnet
simulate --domain-sample SEED`` for seeds 1..N (body proportions and gait
goals drawn as training draws them), one start phase, then one table: the
conditions, how each run ended, how long it stayed up and the report's speed
against the conditions' reference speed.

    gaitnet-evaluate-domain --policy assets/policies/gaitnet/csn.json [--torque]
        [--coordinator network] [--samples 20] [--seconds 10] [--phase 0.1] [--json out.json]

Needs the release build of the ``gaitnet`` command (``cargo build --release -p gaitnet-cli``).
"""
import argparse
import json
import subprocess
from pathlib import Path

from gaitnet_train.evaluate import GAITNET, add_controller_arguments, controller_flags, require_gaitnet, row


def run_sample(args, seed, out):
    cmd = [str(GAITNET), "simulate", "--seconds", str(args.seconds), "--phase", str(args.phase), "--domain-sample", str(seed), "--out", str(out), "--report"]
    cmd += controller_flags(args)
    done = subprocess.run(cmd, capture_output=True, text=True)
    summary_file = out / "summary.json"
    if not summary_file.exists():
        return {"seed": seed, "exit_code": done.returncode, "error": done.stderr.strip()[-400:]}
    summary = json.loads(summary_file.read_text())
    result = {"seed": seed, "conditions": summary["conditions"], "ended_by": summary["ended_by"], "simulated_s": summary["simulated_s"],
              "reference_speed": summary["reference"]["speed_m_s"]}
    report_file = out / "report" / "report.json"
    if report_file.exists():
        speed = row(json.loads(report_file.read_text()), "speed")
        result["speed"] = speed["both"]["mean"] if speed and speed.get("both") else None
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_controller_arguments(ap)
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--phase", type=float, default=0.1)
    ap.add_argument("--out", default="/tmp/gaitnet_domain_eval")
    ap.add_argument("--json", help="write the table as JSON here")
    a = ap.parse_args()
    require_gaitnet()
    results = [run_sample(a, seed, Path(a.out) / f"sample_{seed}") for seed in range(1, a.samples + 1)]
    print("seed  stride cadence  body (ratios off 1)                        stayed up  ended by                    speed (of ref)")
    for r in results:
        if "error" in r:
            print(f"{r['seed']:4d}  error: {r['error']}")
            continue
        gait = r["conditions"].get("gait", {})
        body = " ".join(f"{k}={v:.2f}" for k, v in r["conditions"].get("body", {}).items())
        speed = r.get("speed")
        shown = f"{speed:.3f} ({speed / r['reference_speed']:5.1%})" if speed else "-"
        print(f"{r['seed']:4d}  {gait.get('stride', 1.0):5.2f}  {gait.get('cadence', 1.0):5.2f}    {body[:42]:42s} {r['simulated_s']:6.2f} s  {r['ended_by'][:26]:26s}  {shown}")
    walked = sum(1 for r in results if r.get("ended_by") == "horizon")
    print(f"{walked} of {len(results)} walk {a.seconds:g} s")
    if a.json:
        Path(a.json).write_text(json.dumps({"walked": walked, "runs": results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
