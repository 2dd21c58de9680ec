"""The paper's actor and critic, and the policy file that holds a trained actor."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from sumo_acl.atomic import atomic_write
from sumo_acl.ppo.masking import lane_mask

#: Written into every policy file; a file of another format or version is refused.
POLICY_FORMAT = "sumo-acl-policy"
POLICY_VERSION = 1

_ACTIVATIONS: dict[str, type[nn.Module]] = {"tanh": nn.Tanh, "relu": nn.ReLU}


def mlp(
    n_in: int, hidden: int, n_out: int, activation: str, out_gain: float, generator: torch.Generator
) -> nn.Sequential:
    """One hidden layer, orthogonal initialisation (hidden gain sqrt 2, output ``out_gain``)."""
    net = nn.Sequential(
        nn.Linear(n_in, hidden), _ACTIVATIONS[activation](), nn.Linear(hidden, n_out)
    )
    for layer, gain in ((net[0], math.sqrt(2.0)), (net[2], out_gain)):
        assert isinstance(layer, nn.Linear)
        nn.init.orthogonal_(layer.weight, gain=gain, generator=generator)
        nn.init.zeros_(layer.bias)
    return net


@dataclass(frozen=True)
class PolicyShape:
    """What a policy file must match: observation size, actions, actor layout."""

    obs_shape: tuple[int, ...]
    n_actions: int
    hidden: int
    activation: str
    lanes_at: int | None = None
    """Flat index of the observation's lanes row when no-op lane changes are masked
    (``[ppo] mask_actions``, ``sumo_acl.ppo.masking``); None: every action may be picked."""


class Actor(nn.Module):
    """Observation matrix -> action logits; one hidden layer (the paper: 128 units)."""

    def __init__(self, shape: PolicyShape, generator: torch.Generator) -> None:
        super().__init__()
        self.shape = shape
        # A small output gain starts the policy near uniform, as in SB3 and CleanRL.
        self.net = mlp(
            int(np.prod(shape.obs_shape)),
            shape.hidden,
            shape.n_actions,
            shape.activation,
            0.01,
            generator,
        )

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Logits of shape (batch, n_actions) for observations of shape (batch, *obs_shape).

        With :attr:`PolicyShape.lanes_at`, no-op lane changes' logits are masked.
        """
        flat = obs.flatten(1)
        logits = self.net(flat)
        if self.shape.lanes_at is None:
            return logits
        offsets = lane_mask(flat.detach().numpy(), self.shape.lanes_at, self.shape.n_actions)
        return logits + torch.from_numpy(offsets)

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        """The most probable action of each observation in a batch (evaluation)."""
        logits = self(torch.as_tensor(obs, dtype=torch.float32))
        return logits.argmax(dim=1).numpy()


class Critic(nn.Module):
    """Observation matrix -> state value; one hidden layer (the paper: 64 units)."""

    def __init__(
        self, obs_shape: tuple[int, ...], hidden: int, activation: str, generator: torch.Generator
    ) -> None:
        super().__init__()
        self.net = mlp(int(np.prod(obs_shape)), hidden, 1, activation, 1.0, generator)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Values of shape (batch,)."""
        return self.net(obs.flatten(1)).squeeze(1)


def save_policy(actor: Actor, path: str | Path) -> None:
    """Write the actor to ``path`` atomically (a temporary file, then a rename)."""
    path = Path(path)
    payload = {
        "format": POLICY_FORMAT,
        "version": POLICY_VERSION,
        "obs_shape": list(actor.shape.obs_shape),
        "n_actions": actor.shape.n_actions,
        "hidden": actor.shape.hidden,
        "activation": actor.shape.activation,
        "lanes_at": actor.shape.lanes_at,
        "state_dict": actor.state_dict(),
    }
    atomic_torch_save(payload, path)


def atomic_torch_save(payload: Any, path: Path) -> None:
    """``torch.save`` that never leaves a half-written file at ``path``."""
    atomic_write(path, lambda tmp: torch.save(payload, tmp))


def first_line(err: BaseException) -> str:
    """An exception's message cut to its first line (torch's load errors run to many)."""
    lines = str(err).strip().splitlines()
    return lines[0].rstrip(". ") if lines else type(err).__name__


def _count(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 1


def _declared_layout(payload: dict[str, Any], path: Path) -> PolicyShape:
    """The layout a policy file declares, each value checked (a hand-edited file says which)."""
    obs = payload.get("obs_shape")
    if not isinstance(obs, (list, tuple)) or not obs or not all(_count(d) for d in obs):
        raise ValueError(
            f"policy file {path}: obs_shape = {obs!r}: not a list of positive integers"
        )
    for name in ("n_actions", "hidden"):
        if not _count(payload.get(name)):
            raise ValueError(
                f"policy file {path}: {name} = {payload.get(name)!r}: not a positive integer"
            )
    activation = payload.get("activation")
    if activation not in _ACTIVATIONS:
        raise ValueError(
            f"policy file {path}: activation = {activation!r}: allowed: "
            + ", ".join(repr(a) for a in _ACTIVATIONS)
        )
    lanes_at = payload.get("lanes_at")  # absent from files written before masking existed
    # The flat index of the lanes row's two values (left, right) in the observation.
    size = math.prod(obs)
    inside = isinstance(lanes_at, int) and not isinstance(lanes_at, bool)
    if lanes_at is not None and not (inside and 0 <= lanes_at < size - 1):
        raise ValueError(
            f"policy file {path}: lanes_at = {lanes_at!r}: not an index of the {size}-value "
            "observation"
        )
    return PolicyShape(tuple(obs), payload["n_actions"], payload["hidden"], activation, lanes_at)


def check_policy_path(path: Path, name: str) -> None:
    """A one-line error unless ``path`` is a file: a folder is told to give its ``name``."""
    if path.is_dir():
        raise ValueError(f"policy file {path}: a folder; give its {name}")
    if not path.is_file():
        raise FileNotFoundError(f"policy file {path}: not found")


def load_policy(path: str | Path, expect: PolicyShape | None = None) -> Actor:
    """Read a policy file; a clear ``ValueError`` if it is not one, or of another shape."""
    path = Path(path)
    check_policy_path(path, "policy.pt")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:
        raise ValueError(
            f"policy file {path}: not a readable torch file ({first_line(err)})"
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != POLICY_FORMAT:
        raise ValueError(f"policy file {path}: not a sumo-acl policy")
    if payload.get("version") != POLICY_VERSION:
        raise ValueError(
            f"policy file {path}: version {payload.get('version')!r}; this sumo-acl reads "
            f"version {POLICY_VERSION}"
        )
    shape = _declared_layout(payload, path)
    if expect is not None and (shape.obs_shape, shape.n_actions) != (
        expect.obs_shape,
        expect.n_actions,
    ):
        raise ValueError(
            f"policy file {path}: observation {shape.obs_shape} and {shape.n_actions} actions; "
            f"the env has observation {expect.obs_shape} and {expect.n_actions} actions"
        )
    weights = payload.get("state_dict")
    if not isinstance(weights, dict) or not all(
        isinstance(t, torch.Tensor) and t.is_floating_point() for t in weights.values()
    ):
        raise ValueError(f"policy file {path}: its state_dict is not a set of float tensors")
    for name, tensor in weights.items():
        if not torch.isfinite(tensor).all():
            # Greedy argmax over NaN logits picks action 0 every step: a silent wrong result.
            raise ValueError(f"policy file {path}: non-finite weights (NaN or inf) in {name}")
    actor = Actor(shape, torch.Generator().manual_seed(0))
    try:
        actor.load_state_dict(weights)
    except RuntimeError as err:
        raise ValueError(
            f"policy file {path}: its weights do not fit the declared layout ({first_line(err)})"
        ) from None
    actor.eval()
    return actor
