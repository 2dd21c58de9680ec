"""Training: the loop shared by the six methods, its rollout workers, records and checkpoints.

The names are loaded on first use, so that the rollout workers' subprocesses, which import
``sumo_acl.train.workers`` and ``sumo_acl.train.collect``, do not load torch.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from sumo_acl.train.trainer import TrainConfig, Trainer, TrainSummary

__all__ = ["TrainConfig", "TrainSummary", "Trainer"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from sumo_acl.train import trainer

        return getattr(trainer, name)
    raise AttributeError(f"module 'sumo_acl.train' has no attribute {name!r}")
