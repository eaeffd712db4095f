"""Tests of ``gaitnet.Muscles`` (the muscle layer, Rust crate ``muscle_sim``).

Two muscle sets:
- a small hand-written MASS file on the built-in humanoid (written to a
  temporary directory), for the validation and consistency tests that need
  no external data;
- the Generative GaitNet files ``../shared/anchors/gaitnet/{skeleton_v11.xml,
  muscle_v6.xml}`` relative to the repository root (304 units), skipped with
  a printed reason when absent.

Cross-checks:
- the coordination QP against SciPy's ``lsq_linear(method="bvls")`` (an
  exact bounded least-squares active-set method) on the same problem, as the
  stacked least-squares problem ``A = [Jc; sqrt(w) I]``, ``b = [tau_des - Fp;
  0]`` with ``w`` from our report, for feasible and infeasible targets;
- the generalised force of ``update``'s body wrenches (from two ``rnea``
  calls) against ``Jc a + Fp`` from ``coordination``.
"""

from pathlib import Path

import numpy as np
import pytest

import gaitnet

REPO_ROOT = Path(__file__).resolve().parents[2]
GAITNET_DIR = REPO_ROOT.parent / "shared" / "anchors" / "gaitnet"
SKELETON_V11 = GAITNET_DIR / "skeleton_v11.xml"
MUSCLE_V6 = GAITNET_DIR / "muscle_v6.xml"

N_QP_STATES = 20
QP_ACT_TOL = 1e-6
QP_OBJ_TOL = 1e-9
FORCE_TOL = 1e-8

# Test units on the built-in humanoid (168.7 cm): hip; hip + knee with a via
# point near the knee (blended between femur and tibia); ankle; trunk; elbow.
TEST_XML = """<Muscle>
  <Unit name="R_Iliacus" f0="800" lm="0.9" lt="0.15">
    <Waypoint body="Pelvis" p="-0.07 0.99 0.06"/>
    <Waypoint body="FemurR" p="-0.08 0.80 0.03"/>
  </Unit>
  <Unit name="R_Rectus_Femoris" f0="1100" lm="0.8" lt="0.25" pen_angle="0.2">
    <Waypoint body="Pelvis" p="-0.07 0.96 0.07"/>
    <Waypoint body="FemurR" p="-0.085 0.70 0.06"/>
    <Waypoint body="FemurR" p="-0.088 0.50 0.05"/>
    <Waypoint body="TibiaR" p="-0.088 0.42 0.045"/>
  </Unit>
  <Unit name="R_Soleus" f0="2500" lm="0.6" lt="0.35" pen_angle="0.4">
    <Waypoint body="TibiaR" p="-0.09 0.33 -0.03"/>
    <Waypoint body="TalusR" p="-0.088 0.045 -0.06"/>
  </Unit>
  <Unit name="L_Soleus" f0="2500" lm="0.6" lt="0.35" pen_angle="0.4">
    <Waypoint body="TibiaL" p="0.09 0.33 -0.03"/>
    <Waypoint body="TalusL" p="0.088 0.045 -0.06"/>
  </Unit>
  <Unit name="R_Tibialis_Anterior" f0="900" lm="0.7" lt="0.3">
    <Waypoint body="TibiaR" p="-0.075 0.33 0.03"/>
    <Waypoint body="TibiaR" p="-0.08 0.10 0.05"/>
    <Waypoint body="TalusR" p="-0.085 0.03 0.12"/>
  </Unit>
  <Unit name="R_Oblique" f0="600" lm="1.0" lt="0.1">
    <Waypoint body="Pelvis" p="-0.10 1.00 0.05"/>
    <Waypoint body="Torso" p="-0.05 1.22 0.08"/>
  </Unit>
  <Unit name="R_Biceps" f0="500" lm="0.8" lt="0.2">
    <Waypoint body="ArmR" p="-0.18 1.33 0.03"/>
    <Waypoint body="ForeArmR" p="-0.18 1.00 0.03"/>
  </Unit>
</Muscle>
"""
TEST_NAMES = ["R_Iliacus", "R_Rectus_Femoris", "R_Soleus", "L_Soleus", "R_Tibialis_Anterior", "R_Oblique", "R_Biceps"]


@pytest.fixture(scope="module")
def test_xml(tmp_path_factory):
    path = tmp_path_factory.mktemp("muscles") / "test_muscles.xml"
    path.write_text(TEST_XML)
    return path


@pytest.fixture(scope="module")
def small(builtin_model, test_xml):
    """(Model, Muscles) of the built-in humanoid with the test units."""
    return builtin_model, gaitnet.Muscles.load(str(test_xml), builtin_model)


@pytest.fixture(scope="module")
def gaitnet_files():
    for f in (SKELETON_V11, MUSCLE_V6):
        if not f.exists():
            reason = f"GaitNet file not found at {f}: skipping the GaitNet muscle checks"
            print(reason)
            pytest.skip(reason)
    return SKELETON_V11, MUSCLE_V6


@pytest.fixture(scope="module")
def gaitnet_muscles(gaitnet_files):
    """(Model, Muscles) of the GaitNet skeleton_v11 / muscle_v6 files."""
    skel, mus = gaitnet_files
    model = gaitnet.Model.load(str(skel))
    return model, gaitnet.Muscles.load(str(mus), model)


def random_state(model, seed, max_angle=0.3, v_scale=0.5):
    q = model.random_configuration(seed, max_angle)
    v = np.random.default_rng(1000 + seed).normal(0.0, v_scale, model.nv)
    return q, v


# --- Loading and properties -------------------------------------------------------------------


def test_small_model_properties(small):
    model, mus = small
    assert mus.n == len(mus) == len(TEST_NAMES)
    assert mus.names == TEST_NAMES
    assert mus.n_actuated == model.n_actuated and mus.root_dofs == model.nv - model.n_actuated
    assert np.array_equal(mus.f_max, [800, 1100, 2500, 2500, 900, 600, 500])
    assert np.all(mus.rest_lengths > 0)
    # lm, lt are fractions of L0.
    assert np.allclose(mus.optimal_fiber_lengths, np.array([0.9, 0.8, 0.6, 0.6, 0.7, 1.0, 0.8]) * mus.rest_lengths, rtol=1e-15)
    assert np.allclose(mus.tendon_slack_lengths, np.array([0.15, 0.25, 0.35, 0.35, 0.3, 0.1, 0.2]) * mus.rest_lengths, rtol=1e-15)
    # L0 is the path length at the zero pose.
    out = mus.update(model.neutral(), np.zeros(model.nv), np.zeros(mus.n))
    assert np.allclose(out["lengths"], mus.rest_lengths, rtol=1e-12)
    assert list(mus.twins) == [-1, -1, 3, 2, -1, -1, -1]
    rel = mus.related_dofs
    assert len(rel) == mus.n and sum(len(r) for r in rel) == mus.total_related_dofs
    dof_names = model.dof_names
    assert [dof_names[i] for i in rel[0]] == ["FemurR[0]", "FemurR[1]", "FemurR[2]"]
    assert all(r.dtype == np.int64 and np.all(np.diff(r) > 0) and r[0] >= mus.root_dofs for r in rel)
    assert mus.model.nv == model.nv
    assert "test_muscles.xml" in mus.source and "n=7" in repr(mus)


def test_gaitnet_loads_304_units(gaitnet_muscles):
    model, mus = gaitnet_muscles
    assert mus.n == 304
    assert len(set(mus.names)) == 304
    assert np.all(mus.rest_lengths > 0) and np.all(np.isfinite(mus.rest_lengths))
    assert np.all(mus.f_max > 0)
    assert mus.n_actuated == model.n_actuated == 50
    twins = mus.twins
    paired = twins >= 0
    assert np.all(twins[twins[paired]] == np.nonzero(paired)[0])
    assert sum(len(r) for r in mus.related_dofs) == mus.total_related_dofs
    print(f"GaitNet muscles: {mus.n} units, {int(paired.sum())} paired, {mus.total_related_dofs} related DoFs, "
          f"L0 in [{mus.rest_lengths.min():.4f}, {mus.rest_lengths.max():.4f}] m")


def test_load_errors(builtin_model, tmp_path):
    with pytest.raises(FileNotFoundError, match="no_such_file.xml"):
        gaitnet.Muscles.load(str(tmp_path / "no_such_file.xml"), builtin_model)
    bad = tmp_path / "bad_f0.xml"
    bad.write_text(TEST_XML.replace('f0="2500"', 'f0="-3"', 1))
    with pytest.raises(ValueError, match=r"bad_f0\.xml:12: Unit 'R_Soleus': attribute `f0`"):
        gaitnet.Muscles.load(str(bad), builtin_model)
    bad = tmp_path / "bad_body.xml"
    bad.write_text(TEST_XML.replace('body="TalusL"', 'body="Hoof"'))
    with pytest.raises(ValueError, match=r"bad_body\.xml:18: Unit 'L_Soleus' / Waypoint #2: attribute `body`: unknown body 'Hoof'"):
        gaitnet.Muscles.load(str(bad), builtin_model)
    bad = tmp_path / "not_xml.xml"
    bad.write_text("<Muscle><Unit")
    with pytest.raises(ValueError, match="not_xml.xml"):
        gaitnet.Muscles.load(str(bad), builtin_model)
    with pytest.raises(ValueError, match="argument 'law'"):
        gaitnet.Muscles.load(str(tmp_path / "bad_f0.xml"), builtin_model, law="hill")
    with pytest.raises(ValueError, match="argument 'via_point_forces'"):
        gaitnet.Muscles.load(str(tmp_path / "bad_f0.xml"), builtin_model, via_point_forces="all")


# --- Forces and coordination data --------------------------------------------------------------

LAYOUTS = [("gaitnet", "blended"), ("physiological", "blended"), ("gaitnet", "primary")]


def check_forces_match_coordination(model, mus, n_states, seed0=0):
    """update's fext, mapped to generalised forces by rnea, equals Jc a + Fp; returns the max relative error."""
    nv, root = model.nv, mus.root_dofs
    zero = np.zeros(nv)
    worst = 0.0
    rng = np.random.default_rng(seed0)
    for s in range(n_states):
        q, v = random_state(model, seed0 + s)
        a = rng.uniform(0.0, 1.0, mus.n)
        out = mus.update(q, v, a)
        assert out["fext"].shape == (model.nbodies, 6)
        assert np.all(out["forces"] >= 0.0)
        c = mus.coordination(q, v)
        # rnea subtracts the external forces: tau = M a + h - sum J_b^T fext_b.
        from_fext = model.rnea(q, v, zero) - model.rnea(q, v, zero, out["fext"])
        from_jc = c["Jc"] @ a + c["Fp"]
        scale = max(1.0, np.abs(from_jc).max())
        err = max(np.abs(from_fext[root:] - from_jc).max(), np.abs(from_fext[:root]).max()) / scale
        tau = mus.torque(q, v, a)
        err = max(err, np.abs(tau[root:] - from_jc).max() / scale, np.abs(tau[:root]).max() / scale)
        assert err <= FORCE_TOL, (s, err)
        worst = max(worst, err)
    return worst


@pytest.mark.parametrize("law, via", LAYOUTS)
def test_small_forces_match_coordination(builtin_model, test_xml, law, via):
    mus = gaitnet.Muscles.load(str(test_xml), builtin_model, law=law, via_point_forces=via)
    worst = check_forces_match_coordination(builtin_model, mus, 20)
    print(f"test muscles ({law}, {via}): max |rnea(0) - rnea(fext) - (Jc a + Fp)| / max(1, |tau|) = {worst:.2e}")


@pytest.mark.parametrize("law, via", LAYOUTS)
def test_gaitnet_forces_match_coordination(gaitnet_files, law, via):
    skel, mus_file = gaitnet_files
    model = gaitnet.Model.load(str(skel))
    mus = gaitnet.Muscles.load(str(mus_file), model, law=law, via_point_forces=via)
    worst = check_forces_match_coordination(model, mus, 10)
    print(f"GaitNet muscles ({law}, {via}): max |rnea(0) - rnea(fext) - (Jc a + Fp)| / max(1, |tau|) = {worst:.2e}")


def check_coordination_layout(model, mus, seed):
    q, v = random_state(model, seed)
    c = mus.coordination(q, v)
    n, m, root = mus.n_actuated, mus.n, mus.root_dofs
    jc, packed, s_joint = c["Jc"], c["Jc_packed"], c["s_joint"]
    assert jc.shape == (n, m) and c["Fp"].shape == (n,) and s_joint.shape == (3, n)
    assert packed.shape == c["moment_arms_packed"].shape == (mus.total_related_dofs,)
    # Packed layout: unit by unit over its related DoFs; Jc is zero elsewhere.
    k = 0
    mask = np.zeros_like(jc, dtype=bool)
    for mi, dofs in enumerate(mus.related_dofs):
        assert np.array_equal(jc[dofs - root, mi], packed[k:k + len(dofs)])
        mask[dofs - root, mi] = True
        k += len(dofs)
    assert np.all(jc[~mask] == 0.0)
    # J^c = moment arm x active force per unit activation: same signs.
    arms = c["moment_arms_packed"]
    assert np.all(packed * arms >= 0.0)
    # s_joint = (row sums of the negative entries, of the positive entries, Fp).
    assert np.all(s_joint[0] <= 0.0) and np.all(s_joint[1] >= 0.0)
    assert np.allclose(s_joint[0], np.where(jc < 0, jc, 0.0).sum(axis=1), rtol=1e-12, atol=1e-12)
    assert np.allclose(s_joint[1], np.where(jc > 0, jc, 0.0).sum(axis=1), rtol=1e-12, atol=1e-12)
    assert np.array_equal(s_joint[2], c["Fp"])
    return c


def test_small_coordination_layout(small):
    model, mus = small
    for seed in range(5):
        check_coordination_layout(model, mus, seed)


def test_gaitnet_coordination_layout(gaitnet_muscles):
    model, mus = gaitnet_muscles
    for seed in range(5):
        c = check_coordination_layout(model, mus, seed)
        assert np.abs(c["Jc"]).max() > 0.0


def test_conditions(small):
    model, mus = small
    q, v = random_state(model, 4)
    a = np.full(mus.n, 0.7)
    try:
        base = mus.update(q, v, a)["forces"]
        w = np.linspace(0.3, 1.0, mus.n)
        mus.set_conditions(weakness=w)
        assert np.array_equal(mus.weakness, w) and np.all(mus.contracture == 1.0)
        # Weakness scales f_max, hence the whole tendon force.
        assert np.allclose(mus.update(q, v, a)["forces"], w * base, rtol=1e-12)
        # Contracture shortens the rest lengths: passive force rises (weakly).
        passive = mus.update(q, v, np.zeros(mus.n))["forces"]
        mus.set_conditions(contracture=np.full(mus.n, 0.8))
        assert np.array_equal(mus.weakness, w) and np.all(mus.contracture == 0.8)
        passive_c = mus.update(q, v, np.zeros(mus.n))["forces"]
        assert np.all(passive_c >= passive) and np.any(passive_c > passive)
    finally:
        mus.set_conditions(np.ones(mus.n), np.ones(mus.n))
    assert np.array_equal(mus.update(q, v, a)["forces"], base)


def test_energy(small):
    model, mus = small
    q, v = random_state(model, 2)
    a = np.linspace(0.0, 1.0, mus.n)
    e = mus.energy(q, v, a)
    assert e["effort"] == pytest.approx(np.sum(a * a), rel=1e-14)
    parts = e["activation_heat"] + e["maintenance_heat"] + e["shortening_heat"] + e["work_rate"]
    assert np.allclose(e["rate"], parts, rtol=1e-14, atol=1e-12)
    assert e["metabolic_rate"] == pytest.approx(e["rate"].sum(), rel=1e-12)
    assert np.all(e["mass"] > 0.0)
    # At zero activation and excitation there is no activation heat.
    e0 = mus.energy(q, v, np.zeros(mus.n))
    assert np.all(e0["activation_heat"] == 0.0) and e0["effort"] == 0.0
    e1 = mus.energy(q, v, a, excitation=np.ones(mus.n))
    assert np.all(e1["activation_heat"] >= e["activation_heat"])


# --- Coordination QP vs SciPy -----------------------------------------------------------------


def objective(J, b, w, a):
    """||b - J a||² + w ||a||² (Eq. 10, with b = tau_des - Fp on the actuated DoFs)."""
    r = b - J @ a
    return float(r @ r + w * (a @ a))


def scipy_solve(J, b, w):
    from scipy.optimize import lsq_linear

    m = J.shape[1]
    A = np.vstack([J, np.sqrt(w) * np.eye(m)])
    rhs = np.concatenate([b, np.zeros(m)])
    res = lsq_linear(A, rhs, bounds=(0.0, 1.0), method="bvls", tol=1e-13, lsq_solver="exact")
    assert res.status > 0, res.message
    return res.x


def check_qp_against_scipy(model, mus, n_states, label):
    pytest.importorskip("scipy")
    root = mus.root_dofs
    rng = np.random.default_rng(12345)
    worst_a, worst_obj, max_iters = 0.0, 0.0, {"warm": 0, "cold": 0}
    mus.reset_warm_start()
    for s in range(n_states):
        q, v = random_state(model, 100 + s)
        c = mus.coordination(q, v)
        J, Fp = c["Jc"], c["Fp"]
        for scale in (1.0, 3.0):  # feasible, then (usually) infeasible
            a_true = rng.uniform(0.0, 1.0, mus.n)
            tau_des = rng.normal(0.0, 100.0, model.nv)  # root entries: ignored
            tau_des[root:] = scale * (J @ a_true + Fp)
            b = tau_des[root:] - Fp
            results = {}
            for start in ("warm", "cold"):
                if start == "cold":
                    mus.reset_warm_start()
                a, rep = mus.solve(q, v, tau_des)
                assert rep["converged"] and rep["kkt_residual"] <= 1e-9, rep
                assert rep["warm_started"] == (start == "warm" and not (s == 0 and scale == 1.0))
                assert np.all((a >= 0.0) & (a <= 1.0))
                assert 1 <= rep["pivoting_iterations"] <= rep["iterations"], rep
                assert rep["residual_torque"] == pytest.approx(np.linalg.norm(b - J @ a), rel=1e-9, abs=1e-12)
                max_iters[start] = max(max_iters[start], rep["iterations"])
                results[start] = (a, rep["w_reg"])
            a, w = results["warm"]
            assert results["cold"][1] == w
            a_ref = scipy_solve(J, b, w)
            f_ref = objective(J, b, w, a_ref)
            for a in (results["warm"][0], results["cold"][0]):
                da = float(np.abs(a - a_ref).max())
                dobj = abs(objective(J, b, w, a) - f_ref) / f_ref
                assert da <= QP_ACT_TOL, (s, scale, da)
                assert dobj <= QP_OBJ_TOL, (s, scale, dobj)
                worst_a, worst_obj = max(worst_a, da), max(worst_obj, dobj)
    print(f"{label}: QP vs scipy lsq_linear(bvls) over {n_states} states x 2 targets x (warm, cold): "
          f"max |a - a_scipy| = {worst_a:.2e}, max relative objective difference = {worst_obj:.2e}, "
          f"max iterations warm {max_iters['warm']}, cold {max_iters['cold']}")


def test_small_qp_matches_scipy(small):
    model, mus = small
    check_qp_against_scipy(model, mus, N_QP_STATES, "test muscles")


def test_gaitnet_qp_matches_scipy(gaitnet_muscles):
    model, mus = gaitnet_muscles
    check_qp_against_scipy(model, mus, N_QP_STATES, "GaitNet muscles")


# --- Validation -------------------------------------------------------------------------------


@pytest.mark.parametrize("which", ["q", "v", "a"])
def test_update_wrong_length(small, which):
    model, mus = small
    args = {"q": model.neutral(), "v": np.zeros(model.nv), "a": np.zeros(mus.n)}
    args[which] = args[which][:-1]
    with pytest.raises(ValueError, match=f"argument '{which}'"):
        mus.update(args["q"], args["v"], args["a"])


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_arguments(small, bad):
    model, mus = small
    q, v, a = model.neutral(), np.zeros(model.nv), np.zeros(mus.n)
    vb = v.copy()
    vb[7] = bad
    with pytest.raises(ValueError, match=r"argument 'v': entry 7 \("):
        mus.coordination(q, vb)
    ab = a.copy()
    ab[2] = bad
    with pytest.raises(ValueError, match=r"argument 'a': entry 2 \(muscle 'R_Soleus'\)"):
        mus.update(q, v, ab)
    qb = q.copy()
    qb[0] = bad
    with pytest.raises(ValueError, match="argument 'q'"):
        mus.solve(qb, v, np.zeros(model.nv))
    tb = np.zeros(model.nv)
    tb[10] = bad
    with pytest.raises(ValueError, match=r"argument 'tau_des': entry 10"):
        mus.solve(q, v, tb)
    with pytest.raises(ValueError, match=r"argument 'excitation': entry 2 \(muscle 'R_Soleus'\)"):
        mus.energy(q, v, a, excitation=ab)


def test_other_invalid_arguments(small):
    model, mus = small
    q, v = model.neutral(), np.zeros(model.nv)
    a = np.full(mus.n, 0.5)
    a[4] = 1.5
    with pytest.raises(ValueError, match=r"argument 'a': entry 4 \(muscle 'R_Tibialis_Anterior'\) is 1.5, must be in \[0, 1\]"):
        mus.update(q, v, a)
    with pytest.raises(ValueError, match=r"argument 'a': entry 4"):
        mus.torque(q, v, a)
    # tau_des has length nv, not n_actuated.
    with pytest.raises(ValueError, match=r"argument 'tau_des': has shape \(50,\), expected \(56,\)"):
        mus.solve(q, v, np.zeros(model.n_actuated))
    with pytest.raises(ValueError, match="argument 'regularization'"):
        mus.solve(q, v, np.zeros(model.nv), regularization=0.0)
    with pytest.raises(ValueError, match="argument 'tolerance'"):
        mus.solve(q, v, np.zeros(model.nv), tolerance=-1.0)
    with pytest.raises(ValueError, match="argument 'max_iterations'"):
        mus.solve(q, v, np.zeros(model.nv), max_iterations=0)
    bad_q = model.neutral()
    bad_q[3:7] = [0.0, 0.0, 0.0, 2.0]
    with pytest.raises(ValueError, match="argument 'q'.*norm"):
        mus.update(bad_q, v, np.zeros(mus.n))
    with pytest.raises(ValueError, match="argument 'q'"):
        mus.update("not an array", v, np.zeros(mus.n))


@pytest.mark.parametrize(
    "weakness, contracture, pattern",
    [
        ({1: 0.0}, {}, r"argument 'weakness': muscle 'R_Rectus_Femoris': weakness 0(\.0)? is outside \(0, 1\]"),
        ({2: 1.2}, {}, r"argument 'weakness': muscle 'R_Soleus': weakness 1.2 is outside \(0, 1\]"),
        ({}, {3: 0.4}, r"argument 'contracture': muscle 'L_Soleus': contracture 0.4 is outside \[0.5, 1\]"),
        ({}, {0: np.nan}, r"argument 'contracture': muscle 'R_Iliacus': contracture NaN"),
    ],
)
def test_out_of_range_conditions(small, weakness, contracture, pattern):
    _, mus = small
    w, c = np.ones(mus.n), np.ones(mus.n)
    for i, x in weakness.items():
        w[i] = x
    for i, x in contracture.items():
        c[i] = x
    with pytest.raises(ValueError, match=pattern):
        mus.set_conditions(w, c)
    # Nothing changed.
    assert np.all(mus.weakness == 1.0) and np.all(mus.contracture == 1.0)


def test_condition_shapes(small):
    _, mus = small
    with pytest.raises(ValueError, match=r"argument 'weakness': has shape \(6,\), expected \(7,\)"):
        mus.set_conditions(weakness=np.ones(mus.n - 1))
    with pytest.raises(ValueError, match="argument 'contracture'"):
        mus.set_conditions(contracture=np.ones((mus.n, 1)))


def test_shipped_musculoskeletal_model_loads_and_coordinates():
    model, muscles = gaitnet.load_musculoskeletal()
    assert (model.nbodies, model.nq, model.nv) == (23, 71, 56)
    assert muscles.n == 316
    assert abs(model.total_mass - 72.9) < 1e-9
    q = model.neutral()
    v = np.zeros(model.nv)
    c = muscles.coordination(q, v)
    assert c["Jc"].shape == (50, 316)
    # Every actuated DoF of the legs is spanned by some muscle.
    assert np.all(np.abs(c["Jc"][:18]).sum(axis=1) > 0)
    with pytest.raises(FileNotFoundError):
        gaitnet.load_musculoskeletal("/nonexistent/model.json")
