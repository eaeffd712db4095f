"""Judges a policy over its training domain as users see it: ``gaitnet
simulate --domain-sample SEED`` for seeds 1..N (body proportions and gait
goals drawn as training draws them), one start phase, then one table: the
conditions, how each run ended, how long it stayed up and the report's speed
against the conditions' reference speed.

With ``--domain CONFIG`` the conditions come from that domain instead (muscle
conditions included): CONFIG is an experiment or run config (its
``env.domain`` and ``env.sampling``) or a cascade config, whose network
``--network`` (default: the last) names the domain. Each seed's draw is
``VecEnv.sample_conditions(seed)``, written beside the run as
``conditions.json`` and played with ``--conditions``.

    gaitnet-evaluate-domain --policy assets/policies/gaitnet/csn.json [--torque]
        [--coordinator network] [--samples 20] [--seconds 10] [--phase 0.1] [--json out.json]
        [--domain configs/cascade_figure3.json [--network lower_body]]

Needs the release build of the ``gaitnet`` command (``cargo build --release -p gaitnet-cli``).
"""
import argparse
import json
import subprocess
from pathlib import Path

import gaitnet

from gaitnet_train import cascade
from gaitnet_train.evaluate import GAITNET, add_controller_arguments, controller_flags, require_gaitnet, row


def domain_env(path, network=None):
    """The environment config whose domain ``--domain`` names (without its cascade: only its draws are needed)."""
    doc = json.loads(Path(path).read_text())
    if "networks" in doc:
        levels = cascade.level_configs(path, "/nonexistent")
        names = [name for name, _, _, _ in levels]
        if network is None:
            network = names[-1]
        if network not in names:
            raise SystemExit(f"--network: {path} trains no network '{network}' (it trains {', '.join(names)})")
        env = next(cfg for name, cfg, _, _ in levels if name == network)["env"]
    elif network is not None:
        raise SystemExit(f"--network: {path} is not a cascade config")
    else:
        env = doc.get("env", {})
    keep = ("model", "domain", "sampling")
    return {k: v for k, v in env.items() if k in keep}


def run_sample(args, seed, out, sampler=None):
    """One 10 s walk of conditions ``seed``: drawn by ``sampler`` (a VecEnv) or by ``--domain-sample``."""
    cmd = [str(GAITNET), "simulate", "--seconds", str(args.seconds), "--phase", str(args.phase), "--out", str(out), "--report"]
    if sampler is None:
        cmd += ["--domain-sample", str(seed)]
    else:
        out.mkdir(parents=True, exist_ok=True)
        (out / "conditions.json").write_text(sampler.sample_conditions(seed) + "\n")
        cmd += ["--conditions", str(out / "conditions.json")]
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
    ap.add_argument("--domain", help="draw from this config's domain (experiment, run or cascade config) instead of the base's")
    ap.add_argument("--network", help="with a cascade config as --domain: the network whose domain (default: the last)")
    a = ap.parse_args()
    require_gaitnet()
    sampler = gaitnet.VecEnv(1, domain_env(a.domain, a.network)) if a.domain else None
    results = [run_sample(a, seed, Path(a.out) / f"sample_{seed}", sampler) for seed in range(1, a.samples + 1)]
    print("seed  stride cadence  body (ratios off 1)                        muscles (units weak / short)  stayed up  ended by                    speed (of ref)")
    for r in results:
        if "error" in r:
            print(f"{r['seed']:4d}  error: {r['error']}")
            continue
        gait = r["conditions"].get("gait", {})
        body = " ".join(f"{k}={v:.2f}" for k, v in r["conditions"].get("body", {}).items())
        speed = r.get("speed")
        shown = f"{speed:.3f} ({speed / r['reference_speed']:5.1%})" if speed else "-"
        muscles = f"{len(r['conditions'].get('weakness', {})):3d} / {len(r['conditions'].get('contracture', {})):3d}"
        print(f"{r['seed']:4d}  {gait.get('stride', 1.0):5.2f}  {gait.get('cadence', 1.0):5.2f}    {body[:42]:42s} {muscles:29s} {r['simulated_s']:6.2f} s  {r['ended_by'][:26]:26s}  {shown}")
    walked = sum(1 for r in results if r.get("ended_by") == "horizon")
    print(f"{walked} of {len(results)} walk {a.seconds:g} s")
    failures = [r["seed"] for r in results if r.get("ended_by") != "horizon"]
    print(f"fell or failed: seeds {failures}" if failures else "none fell")
    if a.json:
        domain = {"config": a.domain, "network": a.network} if a.domain else "base (body and gait)"
        Path(a.json).write_text(json.dumps({"walked": walked, "samples": len(results), "domain": domain,
                                            "failed_seeds": failures, "runs": results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
