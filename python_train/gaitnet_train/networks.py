"""Policy and value networks (paper Table 1: 3 x 512, ReLU) and the running
observation normalisation that the exported graph contains."""
import torch
from torch import nn


def mlp(n_in, widths, n_out):
    """Linear -> ReLU per hidden width, then a linear output layer."""
    layers, prev = [], n_in
    for w in widths:
        layers += [nn.Linear(prev, w), nn.ReLU()]
        prev = w
    layers.append(nn.Linear(prev, n_out))
    return nn.Sequential(*layers)


class ObsNormalizer(nn.Module):
    """Running mean and variance of the observations (Chan et al. parallel
    update), applied as ``clip((obs - mean) / sqrt(var + eps), -clip, clip)``.
    The statistics are buffers: they travel with checkpoints and into ONNX."""

    def __init__(self, dim, clip=10.0, eps=1e-8):
        super().__init__()
        self.register_buffer("mean", torch.zeros(dim, dtype=torch.float64))
        self.register_buffer("var", torch.ones(dim, dtype=torch.float64))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))
        self.clip, self.eps = clip, eps

    @torch.no_grad()
    def update(self, batch):
        """Merges a batch of observations (rows) into the statistics."""
        x = torch.as_tensor(batch, dtype=torch.float64).reshape(-1, self.mean.numel())
        n = x.shape[0]
        if n == 0:
            return
        b_mean, b_var = x.mean(0), x.var(0, unbiased=False)
        total = self.count + n
        delta = b_mean - self.mean
        m2 = self.var * self.count + b_var * n + delta.square() * self.count * n / total
        self.mean += delta * n / total
        self.var.copy_(m2 / total)
        self.count.copy_(total)

    def forward(self, obs):
        mean, std = self.mean.to(obs.dtype), (self.var + self.eps).sqrt().to(obs.dtype)
        return ((obs - mean) / std).clamp(-self.clip, self.clip)


class Policy(nn.Module):
    """Gaussian policy: the normalised observation through an MLP gives the
    mean action; a learnable, state-independent log standard deviation gives
    the exploration noise (one per action dimension)."""

    def __init__(self, obs_dim, action_dim, widths=(512, 512, 512), log_std=0.0):
        super().__init__()
        self.normalizer = ObsNormalizer(obs_dim)
        self.mean = mlp(obs_dim, widths, action_dim)
        self.log_std = nn.Parameter(torch.full((action_dim,), float(log_std)))

    def forward(self, obs):
        """The mean action (what the exported network outputs)."""
        return self.mean(self.normalizer(obs))

    def distribution(self, obs):
        return torch.distributions.Normal(self(obs), self.log_std.exp())


class Value(nn.Module):
    """State value on the policy's normalised observation."""

    def __init__(self, obs_dim, widths=(512, 512, 512)):
        super().__init__()
        self.net = mlp(obs_dim, widths, 1)

    def forward(self, normalized_obs):
        return self.net(normalized_obs).squeeze(-1)
