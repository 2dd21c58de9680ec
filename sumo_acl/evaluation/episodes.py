"""Run a policy (a trained actor or any obs -> action callable) on test episodes; tabulate them."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeAlias, TypeGuard

import gymnasium as gym
import numpy as np

from sumo_acl.envs import SUMO_ENV_ID, register_envs
from sumo_acl.envs.intersection import is_family, network_tasks
from sumo_acl.evaluation.stats import Rate, wilson
from sumo_acl.scenario import Scenario
from sumo_acl.seeds import EVAL_SEED_LIMIT, TRAIN_SEED_LIMIT, is_training_seed
from sumo_acl.sim.events import OUTCOMES

if TYPE_CHECKING:
    from sumo_acl.ppo import Actor

#: Separates the evaluation seed stream from every other use of the user's seed.
_EVAL_STREAM = 0xE7A1
#: The validation stream: scenes from the training range, for tuning without the test scenes.
_VALIDATION_STREAM = 0x7A11
#: Which scenes an evaluation runs: "test" (outside the training range, for results) or
#: "validation" (inside it, for tuning: a search never sees the test scenes).
SPLITS = ("test", "validation")
#: An episode whose minimum time-to-collision is below this is a conflict, s (SUMO's default
#: TTC threshold of its SSM device).
TTC_CONFLICT_S = 3.0
#: An episode whose minimum post-encroachment time is below this is a conflict, s (SUMO's
#: default PET threshold).
PET_CONFLICT_S = 2.0


@dataclass(frozen=True)
class EpisodeRecord:
    """One test episode; the safety measures are NaN where none were measured (or on highway)."""

    n_sv: int
    task: str
    seed: int
    outcome: str
    time: float
    ret: float
    min_ttc: float = math.nan
    """The EV's minimum time-to-collision in the episode, s (SUMO's SSM device)."""
    min_pet: float = math.nan
    """The EV's minimum post-encroachment time in the episode, s (SUMO's SSM device)."""
    discounted: float = math.nan
    """sum_t gamma^t r_t from the start state, when :func:`evaluate` was given ``gamma``."""
    hard_braking: int | None = None
    """SVs the EV made brake harder than comfortable (:mod:`sumo_acl.sim.braking`); None in
    an episodes file from before the measure."""


def check_eval_seeds(seeds: Iterable[int]) -> None:
    """Raise ``ValueError`` if any env seed could also be a training seed."""
    bad = [int(s) for s in seeds if is_training_seed(int(s)) or not 0 <= int(s) < EVAL_SEED_LIMIT]
    if bad:
        raise ValueError(
            f"evaluation seeds {bad[:5]}: in the training range [0, {TRAIN_SEED_LIMIT}) or out of "
            f"range; evaluation seeds lie in [{TRAIN_SEED_LIMIT}, {EVAL_SEED_LIMIT})"
        )


def eval_seeds(seed: int, n_sv: int, episodes: int) -> np.ndarray:
    """Env seeds of the test episodes at ``n_sv``: all outside the training range."""
    rng = np.random.default_rng([_EVAL_STREAM, seed, n_sv])
    seeds = rng.integers(TRAIN_SEED_LIMIT, EVAL_SEED_LIMIT, size=episodes, dtype=np.int64)
    check_eval_seeds(seeds)
    return seeds


def validation_seeds(seed: int, n_sv: int, episodes: int) -> np.ndarray:
    """Env seeds of validation episodes at ``n_sv``: from the training range, never a test one."""
    rng = np.random.default_rng([_VALIDATION_STREAM, seed, n_sv])
    return rng.integers(0, TRAIN_SEED_LIMIT, size=episodes, dtype=np.int64)


def split_seeds(split: str, seed: int, n_sv: int, episodes: int) -> np.ndarray:
    """The env seeds of ``split`` (see :data:`SPLITS`)."""
    if split == "test":
        return eval_seeds(seed, n_sv, episodes)
    if split == "validation":
        return validation_seeds(seed, n_sv, episodes)
    raise ValueError(f"split {split!r}: allowed: {', '.join(SPLITS)}")


def check_ssm(env_id: str, ssm: bool) -> None:
    """Raise ``ValueError`` if safety measures are asked of an env without them (not SUMO)."""
    if ssm and env_id != SUMO_ENV_ID:
        raise ValueError(f"safety measures (ssm) need the SUMO env, not {env_id}")


def make_eval_env(
    env_id: str, scenario: Scenario, ssm: bool = False, render_mode: str | None = None
) -> gym.Env[Any, Any]:
    """The test env, without Gymnasium's wrappers; ``ssm`` (SUMO only) adds safety measures."""
    register_envs()
    check_ssm(env_id, ssm)
    # Every evaluation counts the SVs the EV makes brake hard (a column of every table).
    kwargs: dict[str, Any] = {
        "scenario": scenario, "disable_env_checker": True, "hard_braking": True,
    }  # fmt: skip
    if ssm:
        kwargs["ssm"] = True
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    return gym.make(env_id, **kwargs).unwrapped


#: What :func:`~sumo_acl.evaluation.evaluate` runs: a trained actor (greedy), an SB3 model
#: (deterministic), or any callable obs -> action.
Policy: TypeAlias = "Actor | Callable[[np.ndarray], int] | Any"


def _is_actor(policy: Policy) -> TypeGuard[Actor]:
    # Only a loaded sumo_acl.ppo.policy makes actors: a driver's evaluation (and its worker
    # processes) need not load torch.
    module = sys.modules.get("sumo_acl.ppo.policy")
    return module is not None and isinstance(policy, module.Actor)


def as_callable(policy: Policy) -> Callable[[np.ndarray], int]:
    """An obs -> action function.

    An actor's greedy action, an SB3 model's deterministic one, or the callable itself.
    """
    if _is_actor(policy):
        return lambda obs: int(policy.greedy(obs[None])[0])
    predict = getattr(policy, "predict", None)
    if callable(predict):  # a stable-baselines3 model or policy: its deterministic action
        return lambda obs: int(predict(obs, deterministic=True)[0])
    if not callable(policy):
        raise TypeError(f"policy: an Actor or a callable obs -> action, not {type(policy)}")
    return policy


@dataclass(frozen=True)
class Episode:
    """One test episode of an evaluation: what it runs, from its place in the plan alone."""

    n_sv: int
    index: int
    """The episode's number among those at its N_sv, from 0."""
    task: str
    seed: int
    """The env seed (:func:`split_seeds`)."""


def episode_plan(
    split: str, seed: int, n_sv_values: Sequence[int], episodes: int, tasks: Sequence[str]
) -> list[Episode]:
    """Every episode of an evaluation, in its order: N_sv by N_sv, ``tasks`` in turn.

    Each episode's seed and task follow from its N_sv and index, never from which process
    runs it or what ran before, so the episodes may be run in any order and any process.
    """
    return [
        Episode(n_sv, j, tasks[j % len(tasks)], int(env_seed))
        for n_sv in n_sv_values
        for j, env_seed in enumerate(split_seeds(split, seed, n_sv, episodes))
    ]


#: Decimals an episode record's measures keep (``episodes.csv`` writes them so).
DECIMALS = 6


def kept(value: float) -> float:
    """``value`` as an episode record keeps it: :data:`DECIMALS` decimals.

    NaN becomes ``math.nan``, one object, so that records compare equal, NaNs included.
    """
    value = float(value)
    return math.nan if math.isnan(value) else round(value, DECIMALS)


def run_episode(
    env: gym.Env[Any, Any],
    act: Callable[[np.ndarray], int],
    episode: Episode,
    gamma: float | None = None,
) -> EpisodeRecord:
    """Run ``episode`` on ``env`` (from :func:`make_eval_env`) with the policy ``act``."""
    obs, _ = env.reset(seed=episode.seed, options={"n_sv": episode.n_sv, "task": episode.task})
    total, discounted, weight = 0.0, 0.0, 1.0
    while True:
        action = int(act(obs))
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        discounted += weight * float(reward)
        weight *= gamma if gamma is not None else 0.0
        if terminated or truncated:
            break
    measures = info.get("ssm")
    # Kept as episodes.csv keeps them, so that what evaluate prints and what a report reads
    # from the file are the same numbers (a mean time of 23.049999 against 23.05).
    return EpisodeRecord(
        episode.n_sv, episode.task, episode.seed, info["outcome"], kept(info["time"]),
        kept(total),
        min_ttc=kept(measures.min_ttc) if measures else math.nan,
        min_pet=kept(measures.min_pet) if measures else math.nan,
        discounted=discounted if gamma is not None else math.nan,
        hard_braking=info.get("hard_braking"),
    )  # fmt: skip


def evaluate(
    policy: Policy,
    env_id: str,
    scenario: Scenario,
    n_sv_values: Sequence[int],
    episodes: int,
    seed: int,
    on_episode: Callable[[EpisodeRecord], None] | None = None,
    ssm: bool = False,
    gamma: float | None = None,
    split: str = "test",
    jobs: int = 1,
) -> list[EpisodeRecord]:
    """``episodes`` test episodes at each N_sv; tasks left, straight, right in turn.

    ``policy`` is a trained actor (its greedy action) or any callable obs -> action (a
    reference driver of :mod:`sumo_acl.drivers`, a policy of another library). With ``ssm``
    (SUMO only) each record carries the EV's minimum TTC and PET; with ``gamma`` its
    discounted return from the start state. ``split`` "validation" runs scenes of the training
    range instead of the test scenes (for tuning).

    ``jobs`` above 1 runs the episodes in that many worker processes (libsumo: one simulation
    per process; the policy must pickle): the records are the same, in the same order, as in
    one process, but ``on_episode`` then sees them in the order they finish.
    """
    act = as_callable(policy)
    if split not in SPLITS:  # before any simulator starts
        raise ValueError(f"split {split!r}: allowed: {', '.join(SPLITS)}")
    if jobs < 1:
        raise ValueError(f"jobs = {jobs}: must be at least 1")
    if is_family(scenario):
        raise ValueError(
            f"network.dir = {scenario.network.dir}: a junction family; evaluate on one network "
            "at a time (sumo-acl evaluate --network MEMBER_DIR)"
        )
    check_ssm(env_id, ssm)  # before any worker starts
    # The network's tasks: a T junction's stem has two.
    plan = episode_plan(split, seed, n_sv_values, episodes, network_tasks(scenario))
    if jobs > 1 and len(plan) > 1:
        from sumo_acl.evaluation.workers import run_in_workers

        return run_in_workers(policy, env_id, scenario, plan, jobs, on_episode, ssm, gamma)
    env = make_eval_env(env_id, scenario, ssm=ssm)
    records: list[EpisodeRecord] = []
    try:
        for episode in plan:
            record = run_episode(env, act, episode, gamma)
            records.append(record)
            if on_episode is not None:
                on_episode(record)
    finally:
        env.close()
    return records


@dataclass(frozen=True)
class SafetySummary:
    """Aggregates of one safety measure over the episodes at one N_sv."""

    measured: int
    """Episodes in which SUMO reported the measure at all."""
    median: float | None
    """Median of the per-episode minima over those episodes, s."""
    conflicts: Rate
    """Episodes (of all) whose minimum is below the conflict threshold, with Wilson 95%."""


@dataclass(frozen=True)
class Summary:
    """Outcome rates at one N_sv."""

    n_sv: int
    episodes: int
    rates: dict[str, Rate]
    mean_success_time: float | None
    ttc: SafetySummary | None = None
    """Minimum time-to-collision (threshold :data:`.TTC_CONFLICT_S`); None without SSM."""
    pet: SafetySummary | None = None
    """Minimum post-encroachment time (threshold :data:`.PET_CONFLICT_S`); None without SSM."""
    hard_braking: float | None = None
    """Mean SVs per episode the EV made brake hard, over the episodes that measured it (None:
    none did)."""


def _safety(values: Sequence[float], threshold: float) -> SafetySummary:
    finite = [v for v in values if math.isfinite(v)]
    median = float(np.median(finite)) if finite else None
    return SafetySummary(
        len(finite), median, wilson(sum(v < threshold for v in finite), len(values))
    )


def summarize(records: Sequence[EpisodeRecord], ssm: bool = False) -> list[Summary]:
    """Per-N_sv outcome rates (Wilson 95%), mean success time and mean hard-braking SVs.

    With ``ssm`` also the safety-measure aggregates (records from an evaluation with SSM).
    """
    out = []
    for n_sv in sorted({r.n_sv for r in records}):
        group = [r for r in records if r.n_sv == n_sv]
        rates: dict[str, Rate] = {
            o: wilson(sum(r.outcome == o for r in group), len(group)) for o in OUTCOMES
        }
        times = [r.time for r in group if r.outcome == "success"]
        ttc = _safety([r.min_ttc for r in group], TTC_CONFLICT_S) if ssm else None
        pet = _safety([r.min_pet for r in group], PET_CONFLICT_S) if ssm else None
        mean_time = float(np.mean(times)) if times else None
        braked = [r.hard_braking for r in group if r.hard_braking is not None]
        hard = float(np.mean(braked)) if braked else None
        out.append(Summary(n_sv, len(group), rates, mean_time, ttc, pet, hard))
    return out


def format_table(summaries: Sequence[Summary]) -> str:
    """A plain-text table: one row per N_sv, rates in percent with their intervals.

    ``hard_brakes`` is the mean number of SVs per episode the EV made brake harder than
    comfortable ("-": not measured). Summaries with safety measures get four more columns: the
    share of episodes with a TTC and a PET conflict, and the median minimum TTC and PET.
    """
    with_ssm = any(s.ttc is not None for s in summaries)
    head = f"{'N_sv':>4} {'episodes':>8}  " + "  ".join(f"{o:>18}" for o in OUTCOMES)
    head += f"  {'t_success/s':>11}  {'hard_brakes':>11}"
    if with_ssm:
        head += (f"  {f'TTC<{TTC_CONFLICT_S:g}s %':>10} {'med TTC/s':>9}"
                 f"  {f'PET<{PET_CONFLICT_S:g}s %':>10} {'med PET/s':>9}")  # fmt: skip
    lines = [head]
    for s in summaries:
        cells = "  ".join(
            f"{100 * r.value:5.1f} [{100 * r.low:4.1f},{100 * r.high:5.1f}]"
            for r in (s.rates[o] for o in OUTCOMES)
        )
        t = f"{s.mean_success_time:11.1f}" if s.mean_success_time is not None else f"{'-':>11}"
        hard = f"{s.hard_braking:11.2f}" if s.hard_braking is not None else f"{'-':>11}"
        line = f"{s.n_sv:>4} {s.episodes:>8}  {cells}  {t}  {hard}"
        if with_ssm:
            for m in (s.ttc, s.pet):
                share = f"{100 * m.conflicts.value:10.1f}" if m else f"{'-':>10}"
                median = f"{m.median:9.2f}" if m and m.median is not None else f"{'-':>9}"
                line += f"  {share} {median}"
        lines.append(line)
    return "\n".join(lines)
