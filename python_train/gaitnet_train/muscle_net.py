"""The muscle regression network (paper §4.3): activations from the
coordination problem ``(vec(J^c), F^p, tau_des)``, 3 x 256 with a sigmoid
output, fitted by supervised learning to the exact QP's solutions recorded
in muscle-mode rollouts (``VecEnv`` config ``record_coordination``).

Loss: mean squared activation error against the QP plus the squared torque
error ``|J^c a + F^p - tau_des|^2`` (weight ``torque_weight``, torques scaled
by ``torque_scale``). Accuracy is reported against the exact QP: activation
error and the torque residual of the network next to the QP's own residual
(the QP trades residual for effort, so its residual is the floor)."""
import numpy as np
import torch
from torch import nn

from .networks import ObsNormalizer, mlp

FIELDS = ("jc_packed", "passive", "tau_des", "activations")
#: What a cascade child's muscle network is trained beside (``VecEnv`` records them under a
#: cascade): its node's confidence and the frozen nodes' summed pre-sigmoid outputs.
RESIDUAL_FIELDS = ("alpha", "frozen_logits")


class MuscleNet(nn.Module):
    """(vec(J^c), F^p, tau_des) -> activations in (0, 1)."""

    def __init__(self, n_packed, n_dofs, n_units, widths=(256, 256, 256)):
        super().__init__()
        n_in = n_packed + 2 * n_dofs
        self.normalizer = ObsNormalizer(n_in)
        self.net = mlp(n_in, widths, n_units)

    @staticmethod
    def features(jc, passive, tau_des):
        return torch.cat([jc, passive, tau_des], dim=-1)

    def logits(self, jc, passive, tau_des):
        """The pre-sigmoid outputs (what the exported graph gives)."""
        return self.net(self.normalizer(self.features(jc, passive, tau_des)))

    def forward(self, jc, passive, tau_des):
        return torch.sigmoid(self.logits(jc, passive, tau_des))


class CoordinationMirror:
    """The mirror image of coordination problems and their QP solutions
    about the sagittal plane (left <-> right): the problem of the mirrored
    state with every unit replaced by its twin, with the reflection the
    environments mirror states with (``VecEnv.mirror_maps``): a joint-force
    vector ``x`` over the actuated DoFs reflects to ``dof_signs * x[dof_twins]``,
    activations to ``a[unit_twins]``, and packed J^c entry ``(u, d)`` takes
    ``dof_signs[d]`` times the entry ``(unit_twins[u], dof_twins[d])``. On a
    left/right symmetric model this is exactly the problem of the mirrored
    state (``tests/python``); on a body whose sides differ (the domain draws
    each limb segment's length on its own) it is the problem of the mirrored
    body, which the domain holds as well. So adding the mirrors of recorded
    problems to the muscle network's data teaches it the symmetry the QP
    has, whatever side the rollouts favoured."""

    def __init__(self, pattern, unit_twins, dof_twins, dof_signs):
        units, dofs = (np.asarray(p, np.int64) for p in pattern)
        self.unit_twins, self.dof_twins = np.asarray(unit_twins, np.int64), np.asarray(dof_twins, np.int64)
        self.dof_signs = np.asarray(dof_signs, np.float32)
        index = {(u, d): k for k, (u, d) in enumerate(zip(units.tolist(), dofs.tolist()))}
        try:
            self.jc_source = np.array([index[(self.unit_twins[u], self.dof_twins[d])] for u, d in zip(units, dofs)], np.int64)
        except KeyError as e:
            raise ValueError(f"the coordination pattern is not mirror symmetric: entry (unit, DoF) {e.args[0]} has no twin") from None
        self.jc_sign = self.dof_signs[dofs]

    @classmethod
    def of(cls, env):
        """The mirror of ``gaitnet.VecEnv`` ``env``'s problems (its model's
        reflection and packed layout); ``ValueError`` when the model is not
        left/right symmetric."""
        return cls(env.coordination_pattern, *env.mirror_maps())

    def __call__(self, samples):
        """The mirrored samples (dict of arrays, ``FIELDS``, one row per problem)."""
        jc, passive, tau_des, activations = (np.asarray(samples[k], np.float32) for k in FIELDS)
        return {
            "jc_packed": jc[:, self.jc_source] * self.jc_sign,
            "passive": passive[:, self.dof_twins] * self.dof_signs,
            "tau_des": tau_des[:, self.dof_twins] * self.dof_signs,
            "activations": activations[:, self.unit_twins],
        }

    def augment(self, samples):
        """``samples`` followed by their mirrors."""
        m = self(samples)
        return {k: np.concatenate([np.asarray(samples[k], np.float32), m[k]]) for k in FIELDS}


def torque(jc, passive, activations, units, dofs):
    """``J^c a + F^p`` on the actuated DoFs from packed J^c (``units``,
    ``dofs``: the pattern of ``VecEnv.coordination_pattern``)."""
    contrib = jc * activations[:, units]
    return passive.index_add(1, dofs, contrib)


class MuscleTrainer:
    """Fits a ``MuscleNet`` to a bounded buffer of recorded QP solutions
    (with ``mirror``, a ``CoordinationMirror``, and of their mirror images).
    With ``residual`` the network is a cascade child's: its activations are
    ``sigmoid(frozen_logits + alpha · z)`` of its pre-sigmoid output ``z``,
    the frozen networks' summed logits and its confidence recorded with each
    problem (``RESIDUAL_FIELDS``), as the runtime composes them.

    The buffer is not part of ``state_dict`` (one iteration's problems are
    tens of MB): with ``capacity`` at most the problems one iteration
    records, every fit sees mostly that iteration's problems (the original's
    fresh-data scheme); a larger capacity replays older problems, which a
    resumed run has lost. A resumed muscle network therefore differs from an
    uninterrupted one (the policy, trained on the exact QP, does not)."""

    def __init__(self, pattern, n_dofs, n_units, lr=1e-4, capacity=20000, torque_weight=1.0, torque_scale=10.0, minibatch=128, mirror=None,
                 residual=False):
        if residual and mirror is not None:
            raise ValueError("a cascade child's muscle network (residual) cannot fit mirrored problems: the frozen networks' outputs on them were not recorded")
        self.units, self.dofs = (torch.as_tensor(p, dtype=torch.long) for p in pattern)
        self.mirror, self.residual = mirror, residual
        self.fields = FIELDS + (RESIDUAL_FIELDS if residual else ())
        self.net = MuscleNet(len(self.units), n_dofs, n_units)
        self.optimizer = torch.optim.Adam(self.net.parameters(), lr=lr)
        self.capacity, self.torque_weight, self.torque_scale, self.minibatch = capacity, torque_weight, torque_scale, minibatch
        self.buffer = {k: np.zeros((0, 0), np.float32) for k in self.fields}
        self.fits = 0

    def with_mirrors(self, samples):
        """``samples`` and, with a ``mirror`` (a ``CoordinationMirror``), their mirrors after them."""
        return self.mirror.augment(samples) if self.mirror is not None else samples

    def add(self, samples):
        """Appends recorded samples (dict of arrays, ``FIELDS``) and, with a
        ``mirror``, their mirrors, dropping the oldest beyond capacity."""
        samples = self.with_mirrors(samples)
        missing = [k for k in self.fields if k not in samples]
        if missing:
            raise ValueError(f"coordination samples lack {missing}: a cascade child's muscle network needs the frozen networks' outputs (a manifest with muscle networks)")
        for k in self.fields:
            new = np.asarray(samples[k], np.float32)
            old = self.buffer[k] if self.buffer[k].size else np.zeros((0, new.shape[1]), np.float32)
            self.buffer[k] = np.concatenate([old, new])[-self.capacity:]
        self.update_normalizer(samples)

    def update_normalizer(self, samples):
        """The input statistics updated with ``samples``."""
        self.net.normalizer.update(MuscleNet.features(*(torch.from_numpy(np.asarray(samples[k], np.float32)) for k in FIELDS[:3])))

    def __len__(self):
        return self.buffer["activations"].shape[0]

    def activations(self, t):
        """The activations the network gives on the problems of ``t`` (tensors by field): alone,
        or as a cascade child, ``sigmoid(frozen_logits + alpha · its pre-sigmoid output)``."""
        jc, passive, tau_des = t["jc_packed"], t["passive"], t["tau_des"]
        if self.residual:
            return torch.sigmoid(t["frozen_logits"] + t["alpha"] * self.net.logits(jc, passive, tau_des))
        return self.net(jc, passive, tau_des)

    def loss(self, t):
        """Activation MSE against the QP plus the weighted, scaled torque error, on ``t``."""
        a = self.activations(t)
        act = (a - t["activations"]).square().mean()
        tq = ((torque(t["jc_packed"], t["passive"], a, self.units, self.dofs) - t["tau_des"]) / self.torque_scale).square().mean()
        return act + self.torque_weight * tq

    def _adam_step(self, t, i):
        loss = self.loss({k: v[i] for k, v in t.items()})
        self.optimizer.zero_grad()
        loss.backward()
        self.optimizer.step()
        return loss.item()

    def fit(self, epochs, rng):
        """``epochs`` passes of minibatch Adam over the buffer; the mean loss of the last pass."""
        t = {k: torch.from_numpy(v) for k, v in self.buffer.items()}
        n, last = len(self), []
        for _ in range(epochs):
            order = rng.permutation(n)
            last = [self._adam_step(t, torch.as_tensor(order[s:s + self.minibatch])) for s in range(0, n, self.minibatch)]
        self.fits += 1
        return float(np.mean(last)) if last else float("nan")

    def fit_steps(self, data, steps, rng):
        """``steps`` minibatch Adam steps on ``data`` (dict of arrays,
        ``FIELDS``), each minibatch drawn uniformly with replacement; the mean loss."""
        t = {k: torch.from_numpy(v) for k, v in data.items()}
        n = t["activations"].shape[0]
        losses = [self._adam_step(t, torch.as_tensor(rng.integers(0, n, self.minibatch))) for _ in range(steps)]
        self.fits += 1
        return float(np.mean(losses))

    @torch.no_grad()
    def accuracy(self, samples):
        """Against the exact QP on ``samples``: mean and max absolute activation
        error, the network's torque residual RMS and the QP's, N·m."""
        t = {k: torch.as_tensor(np.asarray(samples[k], np.float32)) for k in self.fields}
        jc, passive, tau_des, target = (t[k] for k in FIELDS)
        a = self.activations(t)
        err = (a - target).abs()
        rms = lambda x: float(x.square().mean().sqrt())
        return {
            "activation_error_mean": float(err.mean()),
            "activation_error_max": float(err.max()),
            "torque_residual_rms_net": rms(torque(jc, passive, a, self.units, self.dofs) - tau_des),
            "torque_residual_rms_qp": rms(torque(jc, passive, target, self.units, self.dofs) - tau_des),
        }

    def state_dict(self):
        return {"net": self.net.state_dict(), "optimizer": self.optimizer.state_dict(), "fits": self.fits}

    def load_state_dict(self, d):
        self.net.load_state_dict(d["net"])
        self.optimizer.load_state_dict(d["optimizer"])
        self.fits = d["fits"]
