"""Training: the loop shared by the five methods, its env pool, records and checkpoints."""

from sumo_acl.train.trainer import TrainConfig, Trainer, TrainSummary

__all__ = ["TrainConfig", "TrainSummary", "Trainer"]
