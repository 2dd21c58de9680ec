"""Run a trained actor on test episodes and tabulate their outcomes per N_sv."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from sumo_acl.envs.intersection import TASKS
from sumo_acl.envs.reward import OUTCOMES
from sumo_acl.evaluation.stats import Rate, wilson
from sumo_acl.ppo import Actor
from sumo_acl.scenario import Scenario
from sumo_acl.seeds import EVAL_SEED_LIMIT, TRAIN_SEED_LIMIT
from sumo_acl.train.envpool import make_env

#: Separates the evaluation seed stream from every other use of the user's seed.
_EVAL_STREAM = 0xE7A1


@dataclass(frozen=True)
class EpisodeRecord:
    """One test episode."""

    n_sv: int
    task: str
    seed: int
    outcome: str
    time: float
    ret: float


def eval_seeds(seed: int, n_sv: int, episodes: int) -> np.ndarray:
    """Env seeds of the test episodes at ``n_sv``: all outside the training range."""
    rng = np.random.default_rng([_EVAL_STREAM, seed, n_sv])
    return rng.integers(TRAIN_SEED_LIMIT, EVAL_SEED_LIMIT, size=episodes, dtype=np.int64)


def evaluate(
    actor: Actor,
    env_id: str,
    scenario: Scenario,
    n_sv_values: Sequence[int],
    episodes: int,
    seed: int,
    on_episode: Callable[[EpisodeRecord], None] | None = None,
) -> list[EpisodeRecord]:
    """``episodes`` greedy-policy episodes at each N_sv; tasks left, straight, right in turn."""
    env = make_env(env_id, scenario)
    records: list[EpisodeRecord] = []
    try:
        for n_sv in n_sv_values:
            for j, env_seed in enumerate(eval_seeds(seed, n_sv, episodes)):
                task = TASKS[j % len(TASKS)]
                obs, _ = env.reset(seed=int(env_seed), options={"n_sv": n_sv, "task": task})
                total = 0.0
                while True:
                    action = int(actor.greedy(obs[None])[0])
                    obs, reward, terminated, truncated, info = env.step(action)
                    total += float(reward)
                    if terminated or truncated:
                        break
                record = EpisodeRecord(
                    n_sv, task, int(env_seed), info["outcome"], info["time"], total
                )
                records.append(record)
                if on_episode is not None:
                    on_episode(record)
    finally:
        env.close()
    return records


@dataclass(frozen=True)
class Summary:
    """Outcome rates at one N_sv."""

    n_sv: int
    episodes: int
    rates: dict[str, Rate]
    mean_success_time: float | None


def summarize(records: Sequence[EpisodeRecord]) -> list[Summary]:
    """Per-N_sv outcome rates (Wilson 95%) and the mean time of the successful episodes."""
    out = []
    for n_sv in sorted({r.n_sv for r in records}):
        group = [r for r in records if r.n_sv == n_sv]
        rates = {o: wilson(sum(r.outcome == o for r in group), len(group)) for o in OUTCOMES}
        times = [r.time for r in group if r.outcome == "success"]
        out.append(Summary(n_sv, len(group), rates, float(np.mean(times)) if times else None))
    return out


def format_table(summaries: Sequence[Summary]) -> str:
    """A plain-text table: one row per N_sv, rates in percent with their intervals."""
    head = f"{'N_sv':>4} {'episodes':>8}  " + "  ".join(f"{o:>18}" for o in OUTCOMES)
    lines = [head + f"  {'t_success/s':>11}"]
    for s in summaries:
        cells = "  ".join(
            f"{100 * r.value:5.1f} [{100 * r.low:4.1f},{100 * r.high:5.1f}]"
            for r in (s.rates[o] for o in OUTCOMES)
        )
        t = f"{s.mean_success_time:11.1f}" if s.mean_success_time is not None else f"{'-':>11}"
        lines.append(f"{s.n_sv:>4} {s.episodes:>8}  {cells}  {t}")
    return "\n".join(lines)
