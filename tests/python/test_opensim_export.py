"""The OpenSim export (``gaitnet model export --osim``) checked with OpenSim
itself: the shipped model's file loads and initialises; its mass and centre
of mass, muscle parameters and curves are ours (the curves within their
documented departures); it simulates forward; at 20 seeded random poses
every body frame sits where ours does, and every muscle-tendon length and
moment arm is ours.

Our side comes from the ``gaitnet`` module; the file from the release
``gaitnet`` command: ``$GAITNET_BIN``, else ``target/release/gaitnet`` of
this checkout (``$CARGO_TARGET_DIR`` honoured), else ``gaitnet`` on the PATH.
Skipped, with the reason, without OpenSim (``pip install opensim``) or the command.

Coordinates (docs/opensim.md): the free root ``<body>_ry, _rz, _rx`` (rotations
about ground's y, z, x in that order) and ``_tx, _ty, _tz``; a ball joint
``<body>_rx, _rz, _ry`` (``R = Rx Rz Ry`` about the joint frame's axes); a
revolute joint one coordinate named after its body. OpenSim's moment arm
about a coordinate is ``-dL/dq``; ours is a central difference of our path
lengths through the same mapping.
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import gaitnet

osim = pytest.importorskip("opensim")

REPO_ROOT = Path(__file__).resolve().parents[2]
POSES = 20
SEED = 20261224
# Tolerances of the issue: mass and COM 0.1 %, lengths 1 mm, moment arms 2 mm.
MASS_REL_TOL = 1e-3
LENGTH_TOL_M = 1e-3
MOMENT_ARM_TOL_M = 2e-3
# Root sampling around its default pose (its translation range is ±50 m): rad, m.
ROOT_ROTATION_SPREAD = 0.3
ROOT_TRANSLATION_SPREAD_M = 0.2
# Central-difference step of our moment arms, rad.
STEP = 1e-6
# De Groote et al. 2016's tendon curve c1 exp(k_T (l - c2)) - c3 (ours: 0 where negative).
C1, C2, C3 = 0.2, 0.995, 0.25
# How far OpenSim's curves depart from ours (docs/opensim.md), over f_max:
# its tendon curve is rescaled to vanish at the slack length, its passive
# curve offset to vanish at 0.2 l_opt.
TENDON_CURVE_TOL = 0.011
PASSIVE_CURVE_TOL = 0.019


def gaitnet_binary():
    """The `gaitnet` command to export with (see the module docs); skips when none is found."""
    if os.environ.get("GAITNET_BIN"):
        return os.environ["GAITNET_BIN"]
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO_ROOT / "target"))
    built = target / "release" / "gaitnet"
    if built.exists():
        return str(built)
    on_path = shutil.which("gaitnet")
    if on_path:
        return on_path
    reason = f"no gaitnet command ($GAITNET_BIN, {built} or the PATH): skipping the OpenSim export checks"
    print(reason)
    pytest.skip(reason)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """(OpenSim model, its initialised state, our Model, our Muscles) of the shipped model."""
    path = tmp_path_factory.mktemp("osim") / "shipped.osim"
    subprocess.run([gaitnet_binary(), "model", "export", "--osim", str(path)], check=True)
    model = osim.Model(str(path))
    state = model.initSystem()
    ours, muscles = gaitnet.load_musculoskeletal()
    return model, state, ours, muscles


def axis_quaternion(axis, angle):
    """Unit quaternion (x, y, z, w) of a rotation by `angle` rad about coordinate axis 0, 1 or 2."""
    q = np.zeros(4)
    q[axis] = np.sin(angle / 2)
    q[3] = np.cos(angle / 2)
    return q


def quaternion_product(a, b):
    """Hamilton product of (x, y, z, w) quaternions: the rotation `a` then, in its frame, `b`."""
    av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - av @ bv]])


def sequence(*rotations):
    """The quaternion of body-fixed rotations ((axis, angle), ...) applied in order."""
    q = np.array([0.0, 0.0, 0.0, 1.0])
    for axis, angle in rotations:
        q = quaternion_product(q, axis_quaternion(axis, angle))
    return q


def our_configuration(ours, values):
    """Our q (nq,) for OpenSim coordinate values {name: value} (see the module docs)."""
    q = np.array(ours.neutral())
    X, Y, Z = 0, 1, 2
    for body in ours.description():
        name, k = body["name"], body["idx_q"]
        c = lambda suffix: values[f"{name}_{suffix}"]  # noqa: E731
        if body["joint"] == "free":
            q[k : k + 3] = [c("tx"), c("ty"), c("tz")]
            q[k + 3 : k + 7] = sequence((Y, c("ry")), (Z, c("rz")), (X, c("rx")))
        elif body["joint"] == "ball":
            q[k : k + 4] = sequence((X, c("rx")), (Z, c("rz")), (Y, c("ry")))
        elif body["joint"] == "revolute":
            q[k] = values[name]
    return q


def joint_coordinates(body):
    """The OpenSim coordinate names of our body's joint (description entry)."""
    name = body["name"]
    return {
        "free": [f"{name}_{s}" for s in ("ry", "rz", "rx", "tx", "ty", "tz")],
        "ball": [f"{name}_{s}" for s in ("rx", "rz", "ry")],
        "revolute": [name],
        "fixed": [],
    }[body["joint"]]


def random_poses(model):
    """POSES seeded {coordinate: value} dicts, each coordinate uniform in its
    range (the root's around its default, see the spreads above)."""
    rng = np.random.default_rng(SEED)
    coords = model.getCoordinateSet()
    poses = []
    for _ in range(POSES):
        values = {}
        for i in range(coords.getSize()):
            c = coords.get(i)
            name, default = c.getName(), c.getDefaultValue()
            if name.startswith("Pelvis_t"):
                lo, hi = default - ROOT_TRANSLATION_SPREAD_M, default + ROOT_TRANSLATION_SPREAD_M
            elif name.startswith("Pelvis_r"):
                lo, hi = default - ROOT_ROTATION_SPREAD, default + ROOT_ROTATION_SPREAD
            else:
                lo, hi = c.getRangeMin(), c.getRangeMax()
            values[name] = rng.uniform(lo, hi)
        poses.append(values)
    return poses


def set_pose(model, state, values):
    coords = model.getCoordinateSet()
    for name, v in values.items():
        coords.get(name).setValue(state, v, False)
    model.realizePosition(state)


def our_lengths(muscles, ours, q):
    return np.array(muscles.update(q, np.zeros(ours.nv), np.zeros(len(muscles.names)))["lengths"])


def test_the_export_loads_with_every_body_coordinate_and_muscle(exported):
    model, _, ours, muscles = exported
    assert model.getNumBodies() == ours.nbodies
    assert model.getNumCoordinates() == ours.nv
    names = [model.getMuscles().get(i).getName() for i in range(model.getMuscles().getSize())]
    assert names == list(muscles.names)


def test_mass_and_centre_of_mass_at_the_default_pose(exported):
    model, state, ours, _ = exported
    state = model.initializeState()
    mass, ours_mass = model.getTotalMass(state), ours.total_mass
    com = np.array(model.calcMassCenterPosition(state).to_numpy())
    ours_com = np.array(ours.center_of_mass(ours.neutral()))
    print(f"\nmass {mass:.6f} kg (ours {ours_mass:.6f}); COM {com} m (ours {ours_com})")
    assert abs(mass - ours_mass) <= MASS_REL_TOL * ours_mass
    assert np.linalg.norm(com - ours_com) <= MASS_REL_TOL * np.linalg.norm(ours_com)


def test_muscle_parameters_and_curves(exported):
    model, _, _, muscles = exported
    shipped = json.loads((REPO_ROOT / "assets" / "model.json").read_text())
    law = shipped["physiological_law"]
    k_t = law["elastic_tendon"]["stiffness"]
    rigid_below = law["elastic_tendon"]["rigid_below_fibre_lengths"]
    units = [osim.DeGrooteFregly2016Muscle.safeDownCast(model.getMuscles().get(i)) for i in range(len(muscles.names))]
    np.testing.assert_allclose([u.get_max_isometric_force() for u in units], muscles.f_max, rtol=1e-12)
    np.testing.assert_allclose([u.get_optimal_fiber_length() for u in units], muscles.optimal_fiber_lengths, rtol=1e-12)
    np.testing.assert_allclose([u.get_tendon_slack_length() for u in units], muscles.tendon_slack_lengths, rtol=1e-12)
    pennation = {m["name"]: m["pennation_rad"] for m in shipped["muscles"]}
    np.testing.assert_allclose(
        [u.get_pennation_angle_at_optimal() for u in units], [pennation[n] for n in muscles.names], rtol=1e-12
    )
    rigid = muscles.tendon_slack_lengths < rigid_below * muscles.optimal_fiber_lengths
    assert [u.get_ignore_tendon_compliance() for u in units] == list(rigid)
    unit = units[int(np.argmin(rigid))]
    # Our tendon carries f_max at this strain; OpenSim's curve agrees there and stays near ours below.
    strain = np.log((1 + C3) / C1) / k_t + C2 - 1
    assert unit.get_tendon_strain_at_one_norm_force() == pytest.approx(strain, rel=1e-12)
    tendon = np.linspace(1, 1 + strain, 2001)
    ours_tendon = np.maximum(0, C1 * np.exp(k_t * (tendon - C2)) - C3)
    tendon_gap = max(abs(unit.calcTendonForceMultiplier(l) - f) for l, f in zip(tendon, ours_tendon))
    k_pe, e0, cap = law["passive_shape"], law["passive_strain_at_f_max"], law["passive_cap_beyond"]
    fibre = np.linspace(0.5, cap, 2001)
    ours_passive = np.where(fibre < 1, 0, (np.exp(k_pe * (fibre - 1) / e0) - 1) / (np.exp(k_pe) - 1))
    passive_gap = max(abs(unit.calcPassiveForceMultiplier(x) - f) for x, f in zip(fibre, ours_passive))
    print(f"\ncurves, OpenSim vs ours over f_max: tendon {tendon_gap:.4f}, passive (up to {cap} l_opt) {passive_gap:.4f}")
    assert tendon_gap < TENDON_CURVE_TOL
    assert passive_gap < PASSIVE_CURVE_TOL


def test_a_forward_simulation_runs(exported):
    model, _, _, _ = exported
    state = model.initializeState()
    model.equilibrateMuscles(state)
    manager = osim.Manager(model)
    manager.initialize(state)
    assert manager.integrate(0.01).getTime() == pytest.approx(0.01)


def test_body_frames_lengths_and_moment_arms_at_random_poses(exported):
    model, state, ours, muscles = exported
    description = ours.description()
    body_set = model.getBodySet()
    osim_muscles = [model.getMuscles().get(i) for i in range(model.getMuscles().getSize())]
    coord_set = model.getCoordinateSet()
    # Per unit, the coordinates of the joints it spans (from our related DoFs).
    dof_body = {b["idx_v"] + k: b for b in description for k in range(b["nv"])}
    spanned = []
    for dofs in muscles.related_dofs:
        bodies = {dof_body[int(d)]["name"]: dof_body[int(d)] for d in dofs}
        spanned.append([c for b in bodies.values() for c in joint_coordinates(b)])
    worst = {"frame": (0.0, ""), "length": (0.0, ""), "moment arm": (0.0, "")}

    def record(kind, err, what):
        if err > worst[kind][0]:
            worst[kind] = (err, what)

    for p, values in enumerate(random_poses(model)):
        set_pose(model, state, values)
        q = our_configuration(ours, values)
        rotations, positions = ours.fk(q)
        for i, body in enumerate(description):
            t = body_set.get(body["name"]).getTransformInGround(state)
            r = np.array([[t.R().get(a, b) for b in range(3)] for a in range(3)])
            err = max(np.abs(t.p().to_numpy() - positions[i]).max(), np.abs(r - rotations[i]).max())
            record("frame", err, f"{body['name']} at pose {p}")
        lengths = our_lengths(muscles, ours, q)
        for m, unit in enumerate(osim_muscles):
            record("length", abs(unit.getLength(state) - lengths[m]), f"{unit.getName()} at pose {p}")
        # Ours: -dL/dc by central differences, one coordinate at a time.
        ours_arms = {}
        for name in {c for cs in spanned for c in cs}:
            plus, minus = dict(values), dict(values)
            plus[name] += STEP
            minus[name] -= STEP
            ours_arms[name] = -(
                our_lengths(muscles, ours, our_configuration(ours, plus))
                - our_lengths(muscles, ours, our_configuration(ours, minus))
            ) / (2 * STEP)
        for m, unit in enumerate(osim_muscles):
            for name in spanned[m]:
                arm = unit.computeMomentArm(state, coord_set.get(name))
                record("moment arm", abs(arm - ours_arms[name][m]), f"{unit.getName()} about {name} at pose {p}")
    print(f"\nOpenSim export vs ours, worst over {POSES} poses (frames: m and rotation-matrix entries):")
    for kind, (err, what) in worst.items():
        print(f"  {kind:10s} {err:.3e}  ({what})")
    assert worst["frame"][0] < 1e-9, worst["frame"]
    assert worst["length"][0] < LENGTH_TOL_M, worst["length"]
    assert worst["moment arm"][0] < MOMENT_ARM_TOL_M, worst["moment arm"]
