"""Input validation of the gaitnet module: malformed arguments raise
ValueError naming the argument; a failed step raises SimulationError (a
RuntimeError); nothing panics."""

import numpy as np
import pytest

import gaitnet


@pytest.fixture(scope="module")
def state(builtin_model):
    m = builtin_model
    return m, m.random_configuration(3, 0.5), np.zeros(m.nv)


def test_properties(builtin_model):
    m = builtin_model
    assert (m.nq, m.nv, m.nbodies) == (71, 56, 23)
    assert len(m.body_names) == m.nbodies and m.body_names[0] == "Pelvis"
    assert len(m.dof_names) == m.nv
    assert abs(m.total_mass - 72.9) < 1e-9
    assert np.array_equal(m.gravity, [0.0, -9.81, 0.0])
    assert m.neutral().shape == (m.nq,)
    q = m.random_configuration(5, 0.3)
    assert np.array_equal(q, m.random_configuration(5, 0.3))
    assert not np.array_equal(q, m.random_configuration(6, 0.3))
    rots, pos = m.fk(q)
    assert rots.shape == (m.nbodies, 3, 3) and pos.shape == (m.nbodies, 3)
    assert m.crba(q).shape == (m.nv, m.nv)
    assert m.fk_velocity(q, np.zeros(m.nv)).shape == (m.nbodies, 6)
    assert m.center_of_mass(q).shape == (3,)
    # Lists are accepted as well as arrays.
    assert np.allclose(m.aba(list(q), [0.0] * m.nv, [0] * m.nv), m.aba(q, np.zeros(m.nv), np.zeros(m.nv)))


@pytest.mark.parametrize("which", ["q", "v", "tau"])
def test_wrong_length(state, which):
    m, q, v = state
    args = {"q": q, "v": v, "tau": np.zeros(m.nv)}
    args[which] = args[which][:-1]
    with pytest.raises(ValueError, match=f"argument '{which}'"):
        m.aba(args["q"], args["v"], args["tau"])


def test_wrong_ndim_and_type(state):
    m, q, v = state
    with pytest.raises(ValueError, match="argument 'q'"):
        m.fk(q.reshape(1, -1))
    with pytest.raises(ValueError, match="argument 'q'"):
        m.fk("not an array")
    with pytest.raises(ValueError, match="argument 'a'"):
        m.rnea(q, v, np.zeros((m.nv, 1)))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite(state, bad):
    m, q, v = state
    vb = v.copy()
    vb[7] = bad
    with pytest.raises(ValueError, match="argument 'v'"):
        m.aba(q, vb, np.zeros(m.nv))
    qb = q.copy()
    qb[2] = bad
    with pytest.raises(ValueError, match="argument 'q'"):
        m.crba(qb)
    with pytest.raises(ValueError, match="argument 'a'"):
        m.rnea(q, v, vb)


def test_non_unit_quaternion(state):
    m, q, v = state
    qb = q.copy()
    qb[3:7] *= 1.01  # root quaternion
    with pytest.raises(ValueError, match="argument 'q'.*quaternion"):
        m.fk(qb)
    qb = q.copy()
    qb[7:11] = 0.0  # first ball joint
    with pytest.raises(ValueError, match="argument 'q'.*quaternion"):
        m.aba(qb, v, np.zeros(m.nv))
    with pytest.raises(ValueError, match="argument 'q_target'"):
        m.stable_pd(q, v, qb)


def test_fext_shape_and_values(state):
    m, q, v = state
    tau = np.zeros(m.nv)
    with pytest.raises(ValueError, match="argument 'fext'"):
        m.aba(q, v, tau, np.zeros((m.nbodies, 3)))
    with pytest.raises(ValueError, match="argument 'fext'"):
        m.rnea(q, v, tau, np.zeros(6 * m.nbodies))
    f = np.zeros((m.nbodies, 6))
    f[4, 2] = np.nan
    with pytest.raises(ValueError, match="argument 'fext'.*FootPinkyR"):
        m.aba(q, v, tau, f)
    # Explicit None is the same as no external force.
    assert np.array_equal(m.aba(q, v, tau, None), m.aba(q, v, tau))


def test_scalar_arguments(state):
    m, q, v = state
    with pytest.raises(ValueError, match="argument 'h'"):
        m.stable_pd(q, v, q, h=0.0)
    with pytest.raises(ValueError, match="argument 'h'"):
        m.step(q, v, np.zeros(m.nv), h=float("nan"))
    with pytest.raises(ValueError, match="argument 'max_angle'"):
        m.random_configuration(1, -0.1)
    with pytest.raises(ValueError, match="argument 'kind'"):
        m.mirror(q, kind="x")
    with pytest.raises(OverflowError):
        m.random_configuration(-1)


def test_step_raises_on_nan_tau(state):
    m, q, v = state
    tau = np.zeros(m.nv)
    tau[10] = np.nan
    with pytest.raises(RuntimeError, match="non-finite joint force at DoF 10"):
        m.step(q, v, tau)
    with pytest.raises(gaitnet.SimulationError):
        m.step(q, v, tau, contact=False)
    sim = gaitnet.Simulator(m, q=q)
    with pytest.raises(gaitnet.SimulationError):
        sim.step(tau)
    assert np.array_equal(sim.q, q) and sim.time == 0.0  # state untouched by the failed step


def test_step_and_simulator_agree(builtin_model):
    m = builtin_model
    q0 = m.neutral()
    q0[1] += 0.2  # start in the air: no contact, so stick anchors do not matter
    v0 = np.zeros(m.nv)
    tau = np.zeros(m.nv)
    q1, v1 = m.step(q0, v0, tau)
    assert q1.shape == (m.nq,) and v1.shape == (m.nv,)
    # Free fall (semi-implicit Euler): the centre of mass drops by g h² in the first step.
    h = 1.0 / 480.0
    drop = m.center_of_mass(q1)[1] - m.center_of_mass(q0)[1]
    assert drop == pytest.approx(-9.81 * h * h, rel=1e-3)
    sim = gaitnet.Simulator(m, q=q0)
    sim.step(tau)
    assert np.array_equal(sim.q, q1) and np.array_equal(sim.v, v1)
    assert sim.time == pytest.approx(1.0 / 480.0)
    sim.step(tau, n=9)
    assert sim.time == pytest.approx(10.0 / 480.0)
    assert sim.stable_pd(m.neutral()).shape == (m.nv,)
    assert sim.contact_forces.shape == (m.nbodies, 3)
    with pytest.raises(ValueError, match="argument 'q'"):
        sim.q = np.zeros(m.nq)  # zero quaternions


def test_mirror(state):
    m, q, v = state
    mq = m.mirror(q, "q")
    assert np.allclose(m.mirror(mq, "q"), q)
    # Mirroring maps the centre of mass to x -> -x.
    c, mc = m.center_of_mass(q), m.center_of_mass(mq)
    assert np.allclose(mc, c * [-1.0, 1.0, 1.0], atol=1e-12)
    rng = np.random.default_rng(0)
    vv = rng.normal(size=m.nv)
    assert np.allclose(m.mirror(m.mirror(vv, "v"), "v"), vv)
    with pytest.raises(ValueError, match="argument 'x'"):
        m.mirror(vv, "q")


def test_load_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        gaitnet.Model.load(tmp_path / "missing.xml")
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    with pytest.raises(ValueError, match="bad.json"):
        gaitnet.Model.load(bad)
