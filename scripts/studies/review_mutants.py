"""Apply each hand-written mutant of a review (issue 12) to a copy of the tree and run the tests.

Each mutant is one wrong equation or wiring a reviewer tried; every one must make some test
fail. Prints, per mutant, whether the tests killed it and the first failing test.

    .venv/bin/python scripts/studies/review_mutants.py         # each against the test files named
    .venv/bin/python scripts/studies/review_mutants.py --full  # each against the whole suite
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Mutant:
    """A one-place change of the source: ``old`` (which must occur once) becomes ``new``."""

    what: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]


MUTANTS = (
    Mutant("PPO: min of the clipped surrogate changed to max", "sumo_acl/ppo/loss.py",
           "surrogate = torch.min(", "surrogate = torch.max(", ("tests/test_ppo_loss.py",)),
    Mutant("PPO: clipping removed", "sumo_acl/ppo/loss.py",
           "surrogate = torch.min(ratio * advantages, ratio.clamp(1.0 - clip, 1.0 + clip) * "
           "advantages)", "surrogate = ratio * advantages", ("tests/test_ppo_loss.py",)),
    Mutant("PPO: entropy bonus sign flipped", "sumo_acl/ppo/loss.py",
           "-surrogate.mean() - entropy_coef * entropy",
           "-surrogate.mean() + entropy_coef * entropy", ("tests/test_ppo_loss.py",)),
    Mutant("GAE: a truncated step no longer stops the advantage", "sumo_acl/ppo/gae.py",
           "episode_goes_on = (1.0 - terminated[t]) * (1.0 - truncated[t])",
           "episode_goes_on = 1.0 - terminated[t]", ("tests/test_gae.py",)),
    Mutant("GAE: invalid slots no longer boundaries", "sumo_acl/ppo/gae.py",
           "last = np.where(valid[t], last, 0.0)", "last = last", ("tests/test_gae.py",)),
    Mutant("PPO: the update does not pass the invalid slots on", "sumo_acl/ppo/learner.py",
           "s.bootstrap_timeouts,\n            rollout.valid[:n],", "s.bootstrap_timeouts,",
           ("tests/test_ppo.py",)),
    Mutant("reward: alpha1 f(t_c) N_sv^2 changed to N_sv", "sumo_acl/envs/reward.py",
           "n2 = float(n_sv * n_sv)", "n2 = float(n_sv)", ("tests/test_reward.py",)),
    Mutant("reward: f(t_c) inverted", "sumo_acl/envs/reward.py",
           'return 1.0 - fraction if mode == "remaining" else fraction',
           'return fraction if mode == "remaining" else 1.0 - fraction', ("tests/test_reward.py",)),
    Mutant("scenario: alpha3 = +0.05 (a collision rewarded by speed)", "scenarios/paper.toml",
           "alpha3 = -", "alpha3 = +", ("tests/test_reward.py",)),
    Mutant("training env seeds drawn from [0, 2^32)", "sumo_acl/train/trainer.py",
           "int(rng.integers(TRAIN_SEED_LIMIT))", "int(rng.integers(2**32))",
           ("tests/test_train.py",)),
    Mutant("the curriculum fed the last step's reward", "sumo_acl/train/trainer.py",
           "curriculum.update(ep.n_sv, ep.ret)", "curriculum.update(ep.n_sv, r.reward)",
           ("tests/test_train.py",)),
    Mutant("evaluation: n_sv dropped from the seed stream", "sumo_acl/evaluation/episodes.py",
           "default_rng([_EVAL_STREAM, seed, n_sv])", "default_rng([_EVAL_STREAM, seed])",
           ("tests/test_stats.py",)),
    Mutant("report: a cell's mean is the success mean whatever the outcome",
           "sumo_acl/evaluation/cells.py", "t_interval([rate_of(g, outcome).value",
           't_interval([rate_of(g, "success").value', ("tests/test_cells.py",)),
    Mutant("report: the per-seed t-interval replaced by the pooled value",
           "sumo_acl/evaluation/cells.py",
           "t_interval([rate_of(g, outcome).value for g in groups])",
           "t_interval([rate_of(pooled, outcome).value])", ("tests/test_cells.py",)),
    Mutant("training: the resumed success-rate history not restored",
           "sumo_acl/train/trainer.py",
           'outcomes.extend(r["outcome"] == "success" for r in rows)', "pass",
           ("tests/test_train.py",)),
)  # fmt: skip


def copy_tree(dest: Path) -> None:
    """The files git tracks (and uncommitted edits of them), without the venv."""
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    for name in files:
        src = ROOT / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


def run(mutant: Mutant, full: bool) -> tuple[bool, str, float]:
    """(killed, first failing test, seconds)."""
    with tempfile.TemporaryDirectory(prefix="review-mutant-") as tmp:
        tree = Path(tmp)
        copy_tree(tree)
        target = tree / mutant.path
        text = target.read_text()
        if text.count(mutant.old) != 1:
            raise SystemExit(f"{mutant.what}: {mutant.old!r} must occur once in {mutant.path}")
        target.write_text(text.replace(mutant.old, mutant.new))
        tests = ["tests"] if full else list(mutant.tests)
        start = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
            cwd=tree, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(tree)},
        )  # fmt: skip
        seconds = time.perf_counter() - start
        failed = re.findall(r"^FAILED (\S+)", proc.stdout, flags=re.M)
        return proc.returncode != 0, failed[0] if failed else "", seconds


def main() -> int:
    """Run every mutant; exit 1 if one survives."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="run the whole suite per mutant")
    args = parser.parse_args()
    survivors = 0
    print(f"{'mutant':<64} {'killed':>6} {'s':>6}  first failing test")
    for m in MUTANTS:
        killed, test, seconds = run(m, args.full)
        survivors += not killed
        print(f"{m.what:<64} {'yes' if killed else 'NO':>6} {seconds:6.1f}  {test}")
    print(f"{len(MUTANTS) - survivors} of {len(MUTANTS)} killed")
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
