"""The OpenSim-ready set of a report (``report/opensim/``) checked with
OpenSim itself: a 10 s run of the shipped policy recorded at a motion-capture
rate (``gaitnet simulate --seconds 10 --frame-rate 120 --report``, the
release command) is played in OpenSim and its inverse dynamics rerun there.

- Every frame of ``coordinates.mot`` is set on ``model.osim`` and realised;
  every body origin sits where our forward kinematics (the ``gaitnet``
  module) puts it at the run's ``q`` (``trajectory.csv``), within 1 mm.
- OpenSim's ``InverseDynamicsTool`` (``setup_id.xml``: unfiltered
  coordinates, its own spline derivatives, ``external_loads.xml``) gives the
  generalised forces; mapped to the report's sagittal moments and averaged
  over the report's cycles like the report, they agree with ``report.json``
  (RMS over the cycle, of the curve's peak): ankle within 0.5 %, knee and
  hip within 5 % (see ``SAGITTAL``).

Mapping of the moments (docs/opensim.md): OpenSim's generalised force of a
coordinate is the net joint moment about that coordinate's axis, the same
internal moment (parent on child) as our ``rnea``. For a ball joint
(``R = Rx Rz Ry``) the axes are, in the parent frame, ``x``, ``Rx z`` and
``Rx Rz y``; the three forces give the moment vector, which the report
projects on the child's x axis: hip extensor and ankle plantarflexor
positive about +x, knee extensor about −x (the knee's axis is +x).

The command: ``$GAITNET_BIN``, else ``target/release/gaitnet``
(``$CARGO_TARGET_DIR`` honoured), else ``gaitnet`` on the PATH; ONNX Runtime
from ``$ORT_DYLIB_PATH``, else this Python's ``onnxruntime`` wheel. Skipped,
with the reason, without OpenSim (``pip install opensim``) or the command.
"""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import gaitnet
from test_opensim_export import gaitnet_binary

osim = pytest.importorskip("opensim")

SECONDS = 10
# Frames per second of the run: at the 30 Hz control rate the report's
# central differences and OpenSim's quintic spline part just after initial
# contact, where the impact is sharp (hip up to 8 % of the peak); 120 Hz, a
# common motion-capture rate, resolves it (docs/opensim.md).
FRAME_RATE_HZ = 120
POSITION_TOL_M = 1e-3
# Report series: (body of the joint, sign of its child-x component, bound
# on the RMS over the cycle of (OpenSim − report) over the peak of |report|):
# the 5 %; the ankle, whose moment is nearly the ground load's alone,
# 0.5 %.
SAGITTAL = {
    "hip_extensor_moment": ("Femur", 1.0, 0.05),
    "knee_extensor_moment": ("Tibia", -1.0, 0.05),
    "ankle_plantarflexor_moment": ("Talus", 1.0, 0.005),
}
SIDES = {"left": "L", "right": "R"}


def onnx_runtime_env():
    """The environment for the command, with ONNX Runtime found (see the module docs)."""
    env = dict(os.environ)
    if "ORT_DYLIB_PATH" not in env:
        try:
            import onnxruntime
        except ImportError:
            return env
        capi = Path(onnxruntime.__file__).parent / "capi"
        found = sorted(capi.glob("libonnxruntime.so.*"))
        if found:
            env["ORT_DYLIB_PATH"] = str(found[-1])
    return env


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The run folder of a 10 s simulation with its report."""
    out = tmp_path_factory.mktemp("ready_set") / "run"
    command = [gaitnet_binary(), "simulate", "--seconds", str(SECONDS), "--frame-rate", str(FRAME_RATE_HZ)]
    command += ["--out", str(out), "--report"]
    subprocess.run(command, check=True, env=onnx_runtime_env())
    return out


def read_storage(path):
    """(column labels, rows (n, columns)) of an OpenSim .mot/.sto file."""
    lines = path.read_text().splitlines()
    start = lines.index("endheader") + 1
    return lines[start].split("\t"), np.array([[float(x) for x in l.split()] for l in lines[start + 1 :]])


def configurations(run):
    """(time (n,), q (n, nq)) of the run's trajectory.csv."""
    with open(run / "trajectory.csv") as f:
        rows = list(csv.reader(f))[1:]
    data = np.array(rows, dtype=float)
    return data[:, 0], data[:, 3:]


def rotation(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def ball_child_moment(rx, rz, ry, forces):
    """The moment vector in the child frame of a ball joint at angles (rx, rz, ry),
    from the generalised forces of its coordinates (rx, rz, ry)."""
    X, Y, Z = 0, 1, 2
    r_x, r_z = rotation(X, rx), rotation(Z, rz)
    axes = np.column_stack([np.eye(3)[X], r_x @ np.eye(3)[Z], r_x @ r_z @ np.eye(3)[Y]])
    moment_parent = np.linalg.solve(axes.T, forces)
    return (r_x @ r_z @ rotation(Y, ry)).T @ moment_parent


def test_every_frame_plays_where_our_bodies_are(run):
    folder = run / "report" / "opensim"
    model = osim.Model(str(folder / "model.osim"))
    state = model.initSystem()
    coords = model.getCoordinateSet()
    labels, rows = read_storage(folder / "coordinates.mot")
    time, q = configurations(run)
    assert len(rows) == len(q)
    np.testing.assert_allclose(rows[:, 0], time, atol=1e-12)
    ours = gaitnet.Model.load(str(run / "model.json"))
    bodies = model.getBodySet()
    worst = (0.0, "")
    for k, row in enumerate(rows):
        for name, value in zip(labels[1:], row[1:]):
            c = coords.get(name)
            rotational = c.getMotionType() == osim.Coordinate.Rotational
            c.setValue(state, np.radians(value) if rotational else value, False)
        model.assemble(state)
        model.realizePosition(state)
        _, positions = ours.fk(q[k])
        for i, name in enumerate(ours.body_names):
            err = np.abs(bodies.get(name).getPositionInGround(state).to_numpy() - positions[i]).max()
            if err > worst[0]:
                worst = (err, f"{name} at t = {time[k]:.3f} s")
    print(f"\nbody origins over {len(rows)} frames, OpenSim vs ours: worst {worst[0]:.2e} m ({worst[1]})")
    assert worst[0] < POSITION_TOL_M, worst


def cycle_mean(time, values, cycles):
    """The mean over `cycles` (report.json entries) of `values`, each cycle on 101 points."""
    curves = [np.interp(np.linspace(c["start"], c["end"], 101), time, values) for c in cycles]
    return np.mean(curves, axis=0)


def test_opensim_inverse_dynamics_matches_the_report(run, tmp_path, monkeypatch):
    folder = run / "report" / "opensim"
    # The setup's file names are relative to it; OpenSim's API reads them from the working directory.
    monkeypatch.chdir(folder)
    tool = osim.InverseDynamicsTool(str(folder / "setup_id.xml"))
    tool.setResultsDir(str(tmp_path))
    assert tool.run()
    labels, rows = read_storage(tmp_path / "inverse_dynamics.sto")
    force = {name: rows[:, i] for i, name in enumerate(labels)}
    coord_labels, coord_rows = read_storage(folder / "coordinates.mot")
    angle = {name: np.radians(coord_rows[:, i]) for i, name in enumerate(coord_labels)}
    report = json.loads((run / "report" / "report.json").read_text())
    mass = report["body_mass"]
    time = force["time"]
    print(f"\nOpenSim inverse dynamics vs the report, RMS over the cycle / peak (N·m/kg), {SECONDS} s run:")
    failures = []
    for series, (segment, sign, bound) in SAGITTAL.items():
        for side, s in SIDES.items():
            body = segment + s
            if f"{body}_moment" in force:
                sagittal = force[f"{body}_moment"]
            else:
                names = [f"{body}_{a}" for a in ("rx", "rz", "ry")]
                sagittal = np.array(
                    [
                        ball_child_moment(*(angle[n][k] for n in names), [force[f"{n}_moment"][k] for n in names])[0]
                        for k in range(len(time))
                    ]
                )
            cycles = [c for c in report["cycles"] if c["side"] == side]
            ours = next(c for c in report["kinetics"] if c["name"] == series and c["side"] == side)
            theirs = cycle_mean(time, sign * sagittal / mass, cycles)
            peak = np.abs(ours["mean"]).max()
            rms = np.sqrt(np.mean((theirs - np.array(ours["mean"])) ** 2))
            print(f"  {series:28s} {side:5s} peak {peak:.3f}, RMS {rms:.4f} = {100 * rms / peak:.2f} %")
            if rms > bound * peak:
                failures.append(f"{series} {side}: {100 * rms / peak:.2f} % of the peak")
    assert not failures, failures
