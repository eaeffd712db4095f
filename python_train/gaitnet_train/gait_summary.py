"""The healthy-gait summary of a `gaitnet report` (report.json) beside the
normative values (the report's spatiotemporal norms and
`assets/gait_norms.json`; the GRF, power and GPS references are those of the
project's clinical conventions, named in each row): speed, cadence, stride, stance, double
support (mean and the norm's mean ± 2 SD), the sagittal hip/knee/ankle curves
(Pearson correlation with the normative mean curve, the Gait Variable
Score), the Gait Profile Score, the vertical GRF peaks and trough, the ankle
push-off power burst, and the agreement of each main muscle's on/off timing with
its EMG window.

    gaitnet-gait-summary RUN/report/report.json [--markdown]

The normative curve is the file's knots (`assets/gait_norms.json`) joined by
straight lines and sampled where the report samples the cycle (101 points),
for the correlation only; the report's own GVS/GPS use its periodic spline.
"""
import argparse
import json
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SAGITTAL = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion")


def norm_curve(knots, n):
    x = np.array([k[0] for k in knots] + [knots[0][0] + 100.0])
    y = np.array([k[1] for k in knots] + [knots[0][1]])
    return np.interp(np.linspace(0.0, 100.0, n), x, y)


def both_mean(row):
    return row["both"]["mean"] if row.get("both") else np.mean([row[s]["mean"] for s in ("left", "right") if row.get(s)])


def summary(report, norms):
    rows = {r["name"]: r for r in report["spatiotemporal"]["rows"]}
    snorm = report["spatiotemporal_norms"]
    out = []
    for name in ("speed", "cadence", "stride_length", "stance", "double_support"):
        r = rows.get(name)
        if r is None:
            continue
        n = snorm.get(name)
        band = f"{n['mean']:.2f} ({n['mean'] - 2 * n['sd']:.2f}–{n['mean'] + 2 * n['sd']:.2f})" if n else "—"
        out.append((f"{name} ({r['unit']})", f"{both_mean(r):.3f}", band))
    out.append(("toe-off, % of cycle (left / right)", f"{report['toe_off_percent']['left']:.1f} / {report['toe_off_percent']['right']:.1f}", "57–64"))
    strikes = {f["side"]: f for f in report.get("foot_strike", [])}
    flat = [strikes.get(s, {}).get("forefoot_contact") for s in ("left", "right")]
    window = next((f["forefoot_contact_norm"] for f in strikes.values() if f.get("forefoot_contact_norm")), None)
    if any(p is not None for p in flat):
        out.append(("forefoot contact, % of cycle after initial contact (left / right)",
                    " / ".join("—" if p is None else f"{p:.1f}" for p in flat),
                    f"{window[0]:.0f}–{window[1]:.0f} (foot flat)" if window else "—"))
    gvs = {v: g for side in report["gps"]["sides"] for v, g in side["gvs"] if side["side"] == "left"}
    for v in SAGITTAL:
        curves = [k for k in report["kinematics"] if k["name"] == v]
        corr = []
        for k in curves:
            m = np.array(k["mean"])
            corr.append(np.corrcoef(m, norm_curve(norms["kinematics"][v]["knots"], len(m)))[0, 1])
        out.append((f"{v}: correlation with the norm (left / right), GVS left °", " / ".join(f"{c:.3f}" for c in corr) + f", {gvs.get(v, float('nan')):.1f}", "r near 1, GVS small"))
    out.append(("Gait Profile Score, °", f"{report['gps']['overall']:.2f}", "0 is the norm's mean; SD 1.4° in typically developing children, MCID 1.6° (Baker 2009)"))
    vgrf = [k for k in report["kinetics"] if k["name"] == "grf_vertical"]
    for k in vgrf:
        m = np.array(k["mean"])
        stance = m[: int(len(m) * 0.62)]
        half = len(stance) // 2
        out.append((f"vertical GRF, % BW ({k['side']}): first peak / trough / second peak",
                    f"{stance[:half].max():.0f} / {stance[half // 2: half + half // 2].min():.0f} / {stance[half:].max():.0f}", "≈ 110–120 / 70–80 / 110–120 (Winter 2009)"))
    for k in (k for k in report["kinetics"] if k["name"] == "ankle_power"):
        m = list(k["mean"])
        at = 100.0 * m.index(max(m)) / (len(m) - 1)
        out.append((f"peak ankle power (A2 push-off burst), W/kg ({k['side']}), at % of cycle", f"{max(m):.2f} at {at:.0f} %", "a positive burst in late stance, before toe-off (Winter 2009)"))
    for e in report["emg"]:
        if e["side"] == "left":
            on = ", ".join(f"{a:.0f}–{b:.0f}" for a, b in e["simulated_on"])
            emg = ", ".join(f"{a:.0f}–{b:.0f}" for a, b in e["emg_on"])
            out.append((f"{e['muscle']} on, % of cycle (left)", f"{on} (agreement {e['agreement']:.0f} %)", emg))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("report", help="report.json of `gaitnet report`")
    ap.add_argument("--markdown", action="store_true", help="a Markdown table")
    a = ap.parse_args()
    report = json.loads(Path(a.report).read_text())
    norms = json.loads((ROOT / "assets" / "gait_norms.json").read_text())
    rows = summary(report, norms)
    if a.markdown:
        print("| figure | simulated | healthy adults |\n| --- | --- | --- |")
        for r in rows:
            print(f"| {r[0]} | {r[1]} | {r[2]} |")
    else:
        for r in rows:
            print(f"{r[0]:70s} {r[1]:32s} {r[2]}")


if __name__ == "__main__":
    main()
