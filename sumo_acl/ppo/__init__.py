"""The paper's PPO learner: actor and critic, GAE, the clipped update, policy files.

The names are loaded on first use, so that rollout workers, which import
``sumo_acl.ppo.numpy_actor`` only, do not load torch.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# numpy only: loaded at once (and ``gae`` must name the function, not its module).
from sumo_acl.ppo.gae import gae
from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.ppo.rollout import Rollout

if TYPE_CHECKING:
    from sumo_acl.ppo.learner import PPO, UpdateStats
    from sumo_acl.ppo.policy import Actor, Critic, PolicyShape, load_policy, save_policy

#: The torch side, by module.
_WHERE = {
    "PPO": "learner", "UpdateStats": "learner", "Actor": "policy", "Critic": "policy",
    "PolicyShape": "policy", "load_policy": "policy", "save_policy": "policy",
}  # fmt: skip

__all__ = [
    "PPO", "Actor", "Critic", "NumpyActor", "PolicyShape", "Rollout", "UpdateStats", "gae",
    "load_policy", "save_policy",
]  # fmt: skip


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"sumo_acl.ppo.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'sumo_acl.ppo' has no attribute {name!r}")
