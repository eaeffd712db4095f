"""The report's C3D file (`motion.c3d`: virtual markers and a force platform
per foot, `gait_analysis::markers`) read back by the Python package `ezc3d`:
its labels, frames and rates, and the ground forces and centres of pressure
ezc3d computes from the platforms' channels against the run's own contact
forces. Skipped visibly without `ezc3d` or the `gaitnet` command."""

import csv
import subprocess

import numpy as np
import pytest

from test_opensim_export import gaitnet_binary

ezc3d = pytest.importorskip("ezc3d")

# Frames whose vertical force on a foot is below this are left out of the checks: the
# centre of pressure of a nearly unloaded foot is ill-conditioned (N).
LOADED_N = 50.0


def lab_mm(x, y, z):
    """The simulation's frame (y up, m) to the C3D lab frame (z up, mm)."""
    return np.array([1e3 * z, 1e3 * x, 1e3 * y])


def test_the_report_c3d_opens_with_ezc3d_and_its_platforms_give_our_ground_forces(tmp_path):
    run = tmp_path / "run"
    subprocess.run(
        [gaitnet_binary(), "simulate", "--seconds", "4", "--out", str(run), "--report"],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    c = ezc3d.c3d(str(run / "report" / "motion.c3d"), extract_forceplat_data=True)
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    assert labels[:3] == ["LASI", "LPSI", "LTHI"] and len(labels) == 16
    rows = list(csv.DictReader(open(run / "contacts.csv")))
    frames = len(rows)
    assert c["data"]["points"].shape == (4, 16, frames)
    assert np.isfinite(c["data"]["points"][:3]).all()
    assert c["parameters"]["POINT"]["RATE"]["value"][0] == pytest.approx(30.0)
    assert c["data"]["analogs"].shape == (1, 12, frames)
    platforms = c["data"]["platform"]
    assert len(platforms) == 2
    for k, side in enumerate("LR"):
        bodies = [f"Talus{side}", f"FootPinky{side}", f"FootThumb{side}"]
        checked = 0
        for f, row in enumerate(rows):
            force = sum(lab_mm(*(float(row[f"{b}.f{a}"]) for a in "xyz")) / 1e3 for b in bodies)
            if force[2] > LOADED_N:
                # ezc3d gives the force the foot exerts on the platform: minus the ground reaction.
                assert np.allclose(platforms[k]["force"][:, f], -force, atol=1e-2), (side, f)
                fy = [float(row[f"{b}.fy"]) for b in bodies]
                cop_x = sum(float(row[f"{b}.cop_x"]) * w for b, w in zip(bodies, fy) if w > 0) / sum(w for w in fy if w > 0)
                cop_z = sum(float(row[f"{b}.cop_z"]) * w for b, w in zip(bodies, fy) if w > 0) / sum(w for w in fy if w > 0)
                cop = lab_mm(cop_x, 0.0, cop_z)
                assert np.allclose(platforms[k]["center_of_pressure"][:2, f], cop[:2], atol=0.5), (side, f)
                checked += 1
        assert checked > frames // 4, f"{side}: only {checked} loaded frames"
