"""An OpenSim inverse-kinematics result as the reference walk of
``gaitnet simulate --reference FILE.mot`` (``motion::capture``), with the
file written by OpenSim itself.

A 6 s playback of the generated reference gait (``gaitnet simulate
--playback --report``, 110 steps/min, 1.35 m strides) gives the motion: its
report's ``coordinates.mot`` (the export's coordinates, ``anatomy::osim``)
is turned into the coordinates of Rajagopal et al. 2016 (``pelvis_tilt`` …,
``hip_flexion_r`` …, ``knee_angle_r`` positive in flexion, ``ankle_angle_r``,
``subtalar_angle_r``, ``mtp_angle_r``, ``lumbar_*``, ``arm_*``,
``elbow_flex_r``; OpenSim's frame: x forward, y up, z to the right) and
written by OpenSim's ``STOFileAdapter`` as a ``TimeSeriesTable`` in degrees.
``gaitnet simulate --reference walk.mot --playback --seconds 4 --report``
then plays the cycle cut from it, and its report gives the motion's
cadence, stride and stance within the tolerances below.

The inverse of the mapping table of ``motion::capture``: each joint's
rotation in our axes (x to the subject's left, y up, z forward) is
``Rx(-flexion) Rz(adduction) Ry(rotation)`` on the right (the left's y and z
turn over), the export's ball-joint sequence ``Rx Rz Ry``; the ankle's two
oblique axes are fitted to our ball ankle (its rotation about the shank
has no coordinate).

The command and ONNX Runtime are found as in ``test_opensim_ready_set``;
skipped, with the reason, without OpenSim (``pip install opensim``) or the command.
"""

import json
import subprocess

import numpy as np
import pytest

from test_opensim_export import gaitnet_binary
from test_opensim_ready_set import onnx_runtime_env, read_storage

osim = pytest.importorskip("opensim")
Rotation = pytest.importorskip("scipy.spatial.transform").Rotation

# The report of the .mot playback against the report of the motion's own playback.
CADENCE_TOL = 0.01  # fraction: the cut cycle's period is a whole number of 119 Hz frames
STRIDE_TOL = 0.02  # fraction: the root path follows the grounded feet, as for BVH clips
STANCE_TOL_PERCENT = 2.0  # percentage points of the cycle

# Our axes (right side) of the ankle's and the subtalar joint's coordinates (motion::capture).
ANKLE = np.array([-0.97912632, -0.17402245, -0.10501355])
SUBTALAR = np.array([0.12094949, 0.60474746, 0.78717961])
SIDES = {"r": ("R", 1.0), "l": ("L", -1.0)}


def xzy(r):
    """Angles (a, b, c), degrees, with r = Rx(a) Rz(b) Ry(c)."""
    return r.as_euler("XZY", degrees=True)


def two_axes(r, a, b):
    """Angles (alpha, beta), degrees, with r ≈ R_a(alpha) R_b(beta): R_a(alpha) takes b to r b."""

    def angle_about(axis, p, q):
        p, q = p - axis * (axis @ p), q - axis * (axis @ q)
        return np.arctan2(axis @ np.cross(p, q), p @ q)

    alpha = angle_about(a, b, r.apply(b))
    rest = Rotation.from_rotvec(a * alpha).inv() * r
    v = np.cross(b, [1.0, 0.0, 0.0])
    v /= np.linalg.norm(v)
    return np.degrees(alpha), np.degrees(angle_about(b, v, rest.apply(v)))


def rajagopal_coordinates(labels, row):
    """{coordinate: value} (degrees, m) of one row of the export's coordinates.mot."""
    v = dict(zip(labels, row))
    ball = lambda body: Rotation.from_euler("XZY", [v[f"{body}_rx"], v[f"{body}_rz"], v[f"{body}_ry"]], degrees=True)
    out = {}
    # The export's root: R = Ry Rz Rx, then its world position.
    pelvis = Rotation.from_euler("YZX", [v["Pelvis_ry"], v["Pelvis_rz"], v["Pelvis_rx"]], degrees=True)
    a, b, c = xzy(pelvis)
    out.update(pelvis_tilt=-a, pelvis_list=b, pelvis_rotation=c)
    out.update(pelvis_tx=v["Pelvis_tz"], pelvis_ty=v["Pelvis_ty"], pelvis_tz=-v["Pelvis_tx"])
    for s, (S, m) in SIDES.items():
        a, b, c = xzy(ball(f"Femur{S}"))
        out.update({f"hip_flexion_{s}": -a, f"hip_adduction_{s}": m * b, f"hip_rotation_{s}": m * c})
        out[f"knee_angle_{s}"] = v[f"Tibia{S}"]
        mirror = np.array([1.0, m, m])
        ankle, subtalar = two_axes(ball(f"Talus{S}"), ANKLE * mirror, SUBTALAR * mirror / np.linalg.norm(SUBTALAR))
        out.update({f"ankle_angle_{s}": ankle, f"subtalar_angle_{s}": subtalar})
        out[f"mtp_angle_{s}"] = v[f"FootThumb{S}"]
        a, b, c = xzy(ball(f"Shoulder{S}") * ball(f"Arm{S}"))
        out.update({f"arm_flex_{s}": -a, f"arm_add_{s}": m * b, f"arm_rot_{s}": m * c})
        out[f"elbow_flex_{s}"] = v[f"ForeArm{S}"]
    a, b, c = xzy(ball("Spine") * ball("Torso"))
    out.update(lumbar_extension=-a, lumbar_bending=b, lumbar_rotation=c)
    return out


def spatiotemporal(run, name):
    """The report's value `name` (mean over both sides)."""
    report = json.loads((run / "report" / "report.json").read_text())
    return next(r for r in report["spatiotemporal"]["rows"] if r["name"] == name)["both"]["mean"]


def simulate(*args):
    done = subprocess.run([gaitnet_binary(), "simulate", *map(str, args)], check=True, env=onnx_runtime_env(),
                          capture_output=True, text=True)
    return done.stdout


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """(the motion's run, the run of its .mot as the reference, that run's stdout)."""
    root = tmp_path_factory.mktemp("mot_reference")
    motion = root / "motion"
    simulate("--playback", "--seconds", 6, "--report", "--out", motion)
    labels, rows = read_storage(motion / "report" / "opensim" / "coordinates.mot")
    coordinates = [rajagopal_coordinates(labels, row) for row in rows]
    names = list(coordinates[0])
    table = osim.TimeSeriesTable()
    table.setColumnLabels(names)
    for t, c in zip(rows[:, 0], coordinates):
        table.appendRow(float(t), osim.RowVector([float(c[n]) for n in names]))
    table.addTableMetaDataString("inDegrees", "yes")
    walk = root / "walk.mot"
    osim.STOFileAdapter.write(table, str(walk))
    played = root / "played"
    stdout = simulate("--reference", walk, "--playback", "--seconds", 4, "--report", "--out", played)
    return motion, played, stdout


def test_the_mot_reference_has_the_motions_cadence_stride_and_stance(runs):
    motion, played, stdout = runs
    assert "rajagopal convention (from the knees' sign" in stdout, stdout
    figures = {}
    for name in ["cadence", "stride_length", "stance"]:
        figures[name] = (spatiotemporal(motion, name), spatiotemporal(played, name))
    print("motion, .mot reference:", figures)
    (c0, c1), (s0, s1), (p0, p1) = figures["cadence"], figures["stride_length"], figures["stance"]
    assert abs(c1 / c0 - 1) < CADENCE_TOL, figures
    assert abs(s1 / s0 - 1) < STRIDE_TOL, figures
    assert abs(p1 - p0) < STANCE_TOL_PERCENT, figures
    summary = json.loads((played / "summary.json").read_text())
    assert summary["reference_source"].endswith("walk.mot")
