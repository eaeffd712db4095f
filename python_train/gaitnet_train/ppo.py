"""Proximal policy optimisation (Schulman et al. 2017) with generalised
advantage estimation (Schulman et al. 2016), clipping, an optional
adaptive KL penalty and an optional KL-adaptive learning rate (the step
size divided by 1.5 after an update whose approximate KL exceeded twice the
target, multiplied by 1.5 after one below half of it, within
``[lr_min, lr_max]``). The policy's and the value's gradients are clipped
separately. Defaults follow the paper's Table 1 (lr 1e-4, gamma 0.99,
lambda 0.99, clip 0.2, KL target 0.01, minibatch 1024, 4 epochs)."""
from dataclasses import dataclass, asdict

import numpy as np
import torch


@dataclass
class PPOConfig:
    lr: float = 1e-4
    gamma: float = 0.99
    lam: float = 0.99
    clip: float = 0.2
    epochs: int = 4
    minibatch: int = 1024
    value_coef: float = 0.5
    entropy_coef: float = 0.0
    max_grad_norm: float = 0.5
    adaptive_kl: bool = False
    kl_target: float = 0.01
    adaptive_lr: bool = False
    lr_min: float = 1e-6
    lr_max: float = 1e-3

    @staticmethod
    def from_dict(d):
        known = set(PPOConfig.__dataclass_fields__)
        unknown = set(d) - known
        if unknown:
            raise ValueError(f"ppo config: unknown keys {sorted(unknown)} (known: {sorted(known)})")
        return PPOConfig(**d)

    def to_dict(self):
        return asdict(self)


def gae(rewards, values, dones, last_value, gamma, lam):
    """Advantages and returns over a (T, n) rollout. ``rewards`` already hold
    the time-limit bootstrap ``gamma * V(final_obs)`` at truncations, so any
    end of episode (``dones``) stops the recursion."""
    T = rewards.shape[0]
    adv = np.zeros_like(rewards)
    next_adv = np.zeros_like(last_value)
    next_value = last_value
    for t in reversed(range(T)):
        live = 1.0 - dones[t]
        delta = rewards[t] + gamma * next_value * live - values[t]
        next_adv = delta + gamma * lam * live * next_adv
        adv[t] = next_adv
        next_value = values[t]
    return adv, adv + values


class PPO:
    """The learner: a policy, a value function, one Adam optimiser."""

    def __init__(self, policy, value, config):
        self.policy, self.value, self.cfg = policy, value, config
        self.optimizer = torch.optim.Adam(list(policy.parameters()) + list(value.parameters()), lr=config.lr)
        self.kl_coef = 0.0 if not config.adaptive_kl else 0.2

    def losses(self, obs, actions, old_logp, adv, returns, value_only=False):
        """Clipped surrogate, value and entropy terms and the approximate KL
        (with ``value_only`` the loss is the value term alone)."""
        dist = self.policy.distribution(obs)
        logp = dist.log_prob(actions).sum(-1)
        ratio = (logp - old_logp).exp()
        surrogate = torch.min(ratio * adv, ratio.clamp(1 - self.cfg.clip, 1 + self.cfg.clip) * adv)
        value = self.value(self.policy.normalizer(obs))
        value_loss = (value - returns).square().mean()
        entropy = dist.entropy().sum(-1).mean()
        approx_kl = ((ratio - 1) - (logp - old_logp)).mean()
        if value_only:
            loss = self.cfg.value_coef * value_loss
        else:
            loss = -surrogate.mean() + self.cfg.value_coef * value_loss - self.cfg.entropy_coef * entropy + self.kl_coef * approx_kl
        return loss, {"policy_loss": -surrogate.mean().item(), "value_loss": value_loss.item(), "entropy": entropy.item(), "approx_kl": approx_kl.item()}

    def update(self, batch, rng, value_only=False):
        """Epochs of minibatch steps over ``batch`` (flat float32 arrays:
        obs, actions, logp, adv, returns); ``rng`` (numpy) shuffles. With
        ``value_only`` only the value network learns (the policy, the KL
        penalty and the learning rate stay as they are). Returns
        the mean of each loss term over the last epoch and the loss of the
        whole batch before the first and after the last step (``loss_before``,
        ``loss_after``; the KL penalty at the coefficient in use)."""
        t = {k: torch.as_tensor(v) for k, v in batch.items()}
        adv = (t["adv"] - t["adv"].mean()) / (t["adv"].std() + 1e-8)
        n = adv.shape[0]
        with torch.no_grad():
            before, _ = self.losses(t["obs"], t["actions"], t["logp"], adv, t["returns"], value_only)
        for _ in range(self.cfg.epochs):
            order = rng.permutation(n)
            stats = []
            for start in range(0, n, self.cfg.minibatch):
                idx = torch.as_tensor(order[start:start + self.cfg.minibatch])
                loss, s = self.losses(t["obs"][idx], t["actions"][idx], t["logp"][idx], adv[idx], t["returns"][idx], value_only)
                self.optimizer.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.cfg.max_grad_norm)
                torch.nn.utils.clip_grad_norm_(self.value.parameters(), self.cfg.max_grad_norm)
                self.optimizer.step()
                stats.append(s)
        out = {k: float(np.mean([s[k] for s in stats])) for k in stats[0]}
        with torch.no_grad():
            after, _ = self.losses(t["obs"], t["actions"], t["logp"], adv, t["returns"], value_only)
        if self.cfg.adaptive_kl and not value_only:
            # Penalty coefficient adapted toward the KL target (Schulman et al. 2017, §4).
            if out["approx_kl"] > 1.5 * self.cfg.kl_target:
                self.kl_coef *= 2.0
            elif out["approx_kl"] < self.cfg.kl_target / 1.5:
                self.kl_coef /= 2.0
        if self.cfg.adaptive_lr and not value_only:
            lr = self.optimizer.param_groups[0]["lr"]
            if out["approx_kl"] > 2.0 * self.cfg.kl_target:
                lr = max(self.cfg.lr_min, lr / 1.5)
            elif out["approx_kl"] < 0.5 * self.cfg.kl_target:
                lr = min(self.cfg.lr_max, lr * 1.5)
            for g in self.optimizer.param_groups:
                g["lr"] = lr
        out["kl_coef"] = self.kl_coef
        out["lr"] = self.optimizer.param_groups[0]["lr"]
        out["loss_before"], out["loss_after"] = before.item(), after.item()
        return out

    def state_dict(self):
        return {"optimizer": self.optimizer.state_dict(), "kl_coef": self.kl_coef}

    def load_state_dict(self, d):
        self.optimizer.load_state_dict(d["optimizer"])
        self.kl_coef = d["kl_coef"]
