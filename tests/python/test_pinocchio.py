"""Cross-check of gaitnet's dynamics against Pinocchio (PyPI package ``pin``).

For each model (the built-in humanoid and, when present, the GaitNet
skeleton_v11.xml) the same model is built programmatically in Pinocchio from
``Model.description()``: one joint per body (free flyer / spherical /
revolute-unaligned) with the body's placement, and the body's inertia
appended at the identity, so that our link frame *is* Pinocchio's joint frame.
The free root's placement is only its neutral world pose (``q`` holds the
root's world pose), so its Pinocchio joint gets the identity placement.
Fixed bodies (none in these models) are merged into their parent's joint.

Conventions that must agree (and do): ``q`` of a free root = world position +
quaternion (x, y, z, w); its ``v`` = linear then angular velocity in the root
frame; ball joints = quaternion (x, y, z, w) / local angular velocity.
Spatial vectors differ in order: ours are ``[angular; linear]``, Pinocchio's
``[linear; angular]``, so external forces and body velocities are swapped.

Error metric: elementwise relative error ``|ours - pin| / max(1, |pin|)``,
maximised over all entries and all states; asserted ≤ TOL = 1e-9.
States: N_STATES random states per model (q from ``random_configuration``
with seeds 0..N-1, v, tau, a, fext from numpy's default_rng with fixed seeds).
"""

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

TOL = 1e-9
N_STATES = 100
MAX_ANGLE = 1.0


def rel_err(ours, ref):
    """max |ours - ref| / max(1, |ref|), elementwise."""
    ours, ref = np.asarray(ours, dtype=float), np.asarray(ref, dtype=float)
    assert ours.shape == ref.shape, (ours.shape, ref.shape)
    return float(np.max(np.abs(ours - ref) / np.maximum(1.0, np.abs(ref)))) if ref.size else 0.0


class PinModel:
    """A Pinocchio model built from a gaitnet description, with the body → joint map."""

    def __init__(self, model):
        self.model = model
        desc = model.description()
        pm = pin.Model()
        pm.gravity = pin.Motion(np.asarray(model.gravity, dtype=float), np.zeros(3))
        # For each body: (Pinocchio joint id carrying it, pose of its link frame in that joint frame).
        self.body_joint = []
        for b in desc:
            if b["parent"] < 0:
                parent_jid, parent_offset = 0, pin.SE3.Identity()
            else:
                parent_jid, parent_offset = self.body_joint[b["parent"]]
            if b["joint"] == "free":
                placement = parent_offset * pin.SE3.Identity()
            else:
                placement = parent_offset * pin.SE3(np.asarray(b["placement_rotation"]), np.asarray(b["placement_translation"]))
            inertia = pin.Inertia(float(b["mass"]), np.asarray(b["com"]), np.asarray(b["inertia"]))
            kind = b["joint"]
            if kind == "fixed":
                pm.appendBodyToJoint(parent_jid, inertia, placement)
                self.body_joint.append((parent_jid, placement))
                continue
            if kind == "free":
                jm = pin.JointModelFreeFlyer()
            elif kind == "ball":
                jm = pin.JointModelSpherical()
            elif kind == "revolute":
                jm = pin.JointModelRevoluteUnaligned(np.asarray(b["axis"], dtype=float))
            else:
                raise AssertionError(f"unknown joint type {kind!r}")
            jid = pm.addJoint(parent_jid, jm, placement, b["name"])
            pm.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
            assert pm.joints[jid].idx_q == b["idx_q"], (b["name"], pm.joints[jid].idx_q, b["idx_q"])
            assert pm.joints[jid].idx_v == b["idx_v"], (b["name"], pm.joints[jid].idx_v, b["idx_v"])
            self.body_joint.append((jid, pin.SE3.Identity()))
        assert (pm.nq, pm.nv) == (model.nq, model.nv)
        self.pm = pm
        self.pd = pm.createData()
        self.desc = desc

    def fext(self, rows):
        """Our (nbodies, 6) [moment; force] link-frame forces as Pinocchio's per-joint local forces."""
        out = [pin.Force.Zero() for _ in range(self.pm.njoints)]
        for i, row in enumerate(np.asarray(rows)):
            jid, offset = self.body_joint[i]
            out[jid] = out[jid] + offset.act(pin.Force(row[3:], row[:3]))
        vec = pin.StdVec_Force()
        for f in out:
            vec.append(f)
        return vec

    def poses(self, q):
        pin.forwardKinematics(self.pm, self.pd, q)
        rots, poss = [], []
        for jid, offset in self.body_joint:
            x = self.pd.oMi[jid] * offset
            rots.append(x.rotation.copy())
            poss.append(x.translation.copy())
        return np.array(rots), np.array(poss)

    def body_velocities(self, q, v):
        pin.forwardKinematics(self.pm, self.pd, q, v)
        out = []
        for jid, offset in self.body_joint:
            m = offset.actInv(self.pd.v[jid])
            out.append(np.concatenate([m.angular, m.linear]))
        return np.array(out)


def random_states(model, seed=12345):
    """N_STATES reproducible states (q, v, tau, a, fext)."""
    rng = np.random.default_rng(seed)
    for k in range(N_STATES):
        q = model.random_configuration(k, MAX_ANGLE)
        v = rng.normal(0.0, 1.0, model.nv)
        tau = rng.normal(0.0, 20.0, model.nv)
        a = rng.normal(0.0, 5.0, model.nv)
        fext = np.hstack([rng.normal(0.0, 5.0, (model.nbodies, 3)), rng.normal(0.0, 50.0, (model.nbodies, 3))])
        yield q, v, tau, a, fext


@pytest.fixture(scope="module")
def pair(named_model):
    name, model = named_model
    return name, model, PinModel(model)


def record(results, name, quantity, err):
    results.setdefault(name, {})[quantity] = err
    assert err <= TOL, f"{name}: {quantity} max relative error {err:.3e} > {TOL:.0e}"


def test_description_matches_model(pair):
    name, model, pm = pair
    desc = pm.desc
    assert [b["name"] for b in desc] == model.body_names
    assert sum(b["nv"] for b in desc) == model.nv and sum(b["nq"] for b in desc) == model.nq
    assert abs(sum(b["mass"] for b in desc) - model.total_mass) < 1e-12 * model.total_mass
    for b in desc:
        r = np.asarray(b["placement_rotation"])
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)
        assert np.allclose(b["inertia"], np.asarray(b["inertia"]).T)
        assert len(b["lower"]) == len(b["upper"]) == len(b["kp"]) == len(b["kv"]) == len(b["damping"]) == b["nv"]


def test_fk(pair, xcheck_results):
    name, model, pm = pair
    e_rot = e_pos = e_vel = 0.0
    for q, v, *_ in random_states(model):
        rots, poss = model.fk(q)
        ref_r, ref_p = pm.poses(q)
        e_rot = max(e_rot, rel_err(rots, ref_r))
        e_pos = max(e_pos, rel_err(poss, ref_p))
        e_vel = max(e_vel, rel_err(model.fk_velocity(q, v), pm.body_velocities(q, v)))
    record(xcheck_results, name, "fk_rotation", e_rot)
    record(xcheck_results, name, "fk_position", e_pos)
    record(xcheck_results, name, "fk_velocity", e_vel)


def test_aba(pair, xcheck_results):
    name, model, pm = pair
    err = 0.0
    for q, v, tau, _, _ in random_states(model):
        err = max(err, rel_err(model.aba(q, v, tau), pin.aba(pm.pm, pm.pd, q, v, tau)))
    record(xcheck_results, name, "aba", err)


def test_aba_with_external_forces(pair, xcheck_results):
    name, model, pm = pair
    err = 0.0
    for q, v, tau, _, fext in random_states(model):
        err = max(err, rel_err(model.aba(q, v, tau, fext), pin.aba(pm.pm, pm.pd, q, v, tau, pm.fext(fext))))
    record(xcheck_results, name, "aba_fext", err)


def test_rnea(pair, xcheck_results):
    name, model, pm = pair
    err = err_f = 0.0
    for q, v, _, a, fext in random_states(model):
        err = max(err, rel_err(model.rnea(q, v, a), pin.rnea(pm.pm, pm.pd, q, v, a)))
        err_f = max(err_f, rel_err(model.rnea(q, v, a, fext), pin.rnea(pm.pm, pm.pd, q, v, a, pm.fext(fext))))
    record(xcheck_results, name, "rnea", err)
    record(xcheck_results, name, "rnea_fext", err_f)


def test_crba(pair, xcheck_results):
    name, model, pm = pair
    err = 0.0
    for q, *_ in random_states(model):
        m_pin = pin.crba(pm.pm, pm.pd, q)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T  # Pinocchio fills the upper triangle only
        err = max(err, rel_err(model.crba(q), m_pin))
    record(xcheck_results, name, "crba", err)


def test_center_of_mass(pair, xcheck_results):
    name, model, pm = pair
    err = 0.0
    for q, *_ in random_states(model):
        err = max(err, rel_err(model.center_of_mass(q), pin.centerOfMass(pm.pm, pm.pd, q)))
    record(xcheck_results, name, "center_of_mass", err)


def test_stable_pd(pair, xcheck_results):
    """Stable PD against its definition evaluated with Pinocchio:
    tau = -kp (q ⊕ h v ⊖ q*) - kv v - h kv a, with
    a = (M + h diag(kv + damping))⁻¹ (-C(q, v) + tau_pd + tau_other + Jᵀ fext),
    tau_pd = -kp (q ⊕ h v ⊖ q*) - kv v, and zero root entries. The root has
    kp = kv = 0, so Pinocchio's SE(3) (rather than our first-order) free-flyer
    integration does not enter."""
    name, model, pm = pair
    kp = np.concatenate([b["kp"] for b in pm.desc])
    kv = np.concatenate([b["kv"] for b in pm.desc])
    damping = np.concatenate([b["damping"] for b in pm.desc])
    nroot = pm.desc[0]["nv"]
    assert not kp[:nroot].any() and not kv[:nroot].any()
    h = 1.0 / 480.0
    err = 0.0
    for k, (q, v, tau_other, _, fext) in enumerate(random_states(model)):
        q_target = model.random_configuration(10_000 + k, 0.5)
        ours = model.stable_pd(q, v, q_target, h, tau_other, fext)
        q_pred = pin.integrate(pm.pm, q, v * h)
        e = pin.difference(pm.pm, q_target, q_pred)
        tau_pd = -kp * e - kv * v
        bias = pin.rnea(pm.pm, pm.pd, q, v, np.zeros(model.nv), pm.fext(fext))  # C - Jᵀ fext
        mass = pin.crba(pm.pm, pm.pd, q)
        mass = np.triu(mass) + np.triu(mass, 1).T + np.diag(h * (kv + damping))
        acc = np.linalg.solve(mass, tau_pd + tau_other - bias)
        ref = tau_pd - h * kv * acc
        ref[:nroot] = 0.0
        err = max(err, rel_err(ours, ref))
    record(xcheck_results, name, "stable_pd", err)
