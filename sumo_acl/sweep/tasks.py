"""What a sweep worker runs: one training run, or one evaluation shard (one SUMO each).

Plain functions, so that Ray, a process pool or a test can run them; they use exactly the code
of ``sumo-acl train`` and ``sumo-acl evaluate``, hence the same results from the same seeds.
"""

from __future__ import annotations

import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any

from sumo_acl.sweep.plan import EvalShard, TrainJob


def train_task(job: TrainJob) -> dict[str, Any]:
    """Train (or finish) one run; returns its summary as a dict."""
    from sumo_acl.scenario import load_scenario
    from sumo_acl.train import TrainConfig, Trainer

    config = TrainConfig(
        method=job.method, backend=job.backend, episodes=job.episodes, seed=job.seed,
        envs=1, checkpoint_every=job.checkpoint_every,
    )  # fmt: skip
    # Always resume: a retried task continues from its checkpoint, or starts over where an
    # earlier attempt died before its first one (the trainer clears that attempt's files).
    # (A first attempt has no folder yet: nothing to resume, and nothing to say about it.)
    resume = Path(job.folder).exists()
    trainer = Trainer(
        config, load_scenario(job.scenario), job.folder, resume=resume, progress=False
    )
    if trainer.notice:
        print(f"sumo-acl: {trainer.notice}", file=sys.stderr)
    result = asdict(trainer.run())
    result["folder"] = str(result["folder"])
    return result


def eval_task(shard: EvalShard) -> list[Any]:
    """Evaluate a run's policy at one N_sv; returns the episode records."""
    from sumo_acl.envs import ENV_IDS
    from sumo_acl.evaluation import evaluate
    from sumo_acl.ppo import load_policy
    from sumo_acl.scenario import load_scenario

    job = shard.job
    actor = load_policy(Path(job.run.folder) / "policy.pt")
    scenario = load_scenario(job.run.scenario)
    return evaluate(
        actor, ENV_IDS[job.backend], scenario, [shard.n_sv], job.episodes, job.seed,
        ssm=job.ssm,
    )  # fmt: skip
