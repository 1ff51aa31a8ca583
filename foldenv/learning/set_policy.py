"""The candidate-set network: one shared scorer for every candidate transition (DeepSets style).

Each candidate's features (`foldenv.envs.candidates`) go through one per-candidate MLP (phi); a
masked mean and max over the real candidates give a context vector; a second MLP scores
each candidate from [phi_i, context]. The scores are the action logits, one per slot, so the
same weights apply to any number of candidates, and reordering the candidates reorders the
scores with them (permutation invariance); padded slots never enter the context. The value
head reads the context.

With `feasibility`, a third head reads each candidate's own embedding alone and estimates
the probability that its reachability check succeeds (trained on every check the expert
searches made, failed ones included: `training.train`). Its log-probability is added to the
candidate's score, so the policy is pi(a | s) ~ exp(score_a) * P(a reachable): the planner
orders candidates by how likely they lead to the goal *and* pass their check, and the checks
that fail, most of a search's work on a new object, are put off.

As Stable-Baselines3 wants it: `SetPolicy` is a MaskablePPO policy whose mlp_extractor is
the `SetScorer` (latent_pi: the K slot scores, latent_vf: the context) and whose action net
is the identity. The observation is (K, 1 + features): column 0 marks a real candidate.
"""

from __future__ import annotations

import torch
from sb3_contrib.common.maskable.policies import MaskableActorCriticPolicy
from torch import nn


def _mlp(sizes: list[int], last_act: bool = True) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if last_act or i < len(sizes) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class SetScorer(nn.Module):
    """(B, K, 1 + F) candidate sets -> (B, K) scores and (B, 2H) contexts."""

    def __init__(self, n_slots: int, n_features: int, hidden: tuple[int, ...] = (64, 64),
                 feasibility: bool = False):
        super().__init__()
        h = list(hidden)
        self.n_slots, self.n_features = n_slots, n_features
        self.phi = _mlp([n_features] + h)
        self.score = _mlp([h[-1] + 2 * h[-1]] + h + [1], last_act=False)
        self.feasible = _mlp([h[-1], h[-1], 1], last_act=False) if feasibility else None
        self.latent_dim_pi = n_slots
        self.latent_dim_vf = 2 * h[-1]

    def _embed(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        x = features.reshape(features.shape[0], -1, 1 + self.n_features)
        present = x[..., :1] > 0.5  # (B, K, 1)
        e = self.phi(x[..., 1:])
        n = present.sum(1).clamp(min=1)
        mean = (e * present).sum(1) / n
        big = torch.finfo(e.dtype).max
        mx = torch.where(present, e, -big).max(1).values
        mx = torch.where(present.any(1), mx, torch.zeros_like(mx))
        return e, torch.cat([mean, mx], dim=-1)

    def _scores(self, x: torch.Tensor, e: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
        s = self.score(torch.cat([e, ctx[:, None, :].expand(-1, e.shape[1], -1)], dim=-1))[..., 0]
        if self.feasible is not None:
            s = s + nn.functional.logsigmoid(self.feasible(e)[..., 0])
        return torch.where(x[..., 0] > 0.5, s, torch.zeros_like(s))

    def feasibility_logits(self, rows: torch.Tensor) -> torch.Tensor:
        """(N, 1 + F) single candidates -> (N,) logits of their checks succeeding."""
        return self.feasible(self.phi(rows[:, 1:]))[:, 0]

    def scores(self, features: torch.Tensor) -> torch.Tensor:
        """One score per slot (any number of slots); padded slots score 0."""
        x = features.reshape(features.shape[0], -1, 1 + self.n_features)
        return self._scores(x, *self._embed(x))

    def forward(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        x = features.reshape(features.shape[0], -1, 1 + self.n_features)
        e, ctx = self._embed(x)  # once for both heads
        return self._scores(x, e, ctx), ctx

    def forward_actor(self, features: torch.Tensor) -> torch.Tensor:
        return self.scores(features)

    def forward_critic(self, features: torch.Tensor) -> torch.Tensor:
        return self._embed(features)[1]


class SetPolicy(MaskableActorCriticPolicy):
    """MaskablePPO's actor-critic with the SetScorer: `net_arch` is the scorer's hidden sizes,
    `feasibility` adds the reachability head (models saved without one load without it)."""

    def __init__(self, *args, net_arch=None, feasibility: bool = False, **kwargs):
        self._hidden = tuple(net_arch or (64, 64))
        self._feasibility = bool(feasibility)
        super().__init__(*args, net_arch=None, **kwargs)

    def _build_mlp_extractor(self) -> None:
        k, c = self.observation_space.shape
        self.mlp_extractor = SetScorer(k, c - 1, self._hidden, self._feasibility)

    def _build(self, lr_schedule) -> None:
        super()._build(lr_schedule)
        self.action_net = nn.Identity()  # the scorer's outputs are the logits
        self.optimizer = self.optimizer_class(self.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)

    def _get_constructor_parameters(self) -> dict:
        data = super()._get_constructor_parameters()
        data["net_arch"] = self._hidden
        data["feasibility"] = self._feasibility
        return data
