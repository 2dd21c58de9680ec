"""Resources: nothing left behind after close(), and memory flat over many resets."""

from __future__ import annotations

import json
import multiprocessing as mp
import subprocess
import sys

import numpy as np
import pytest

from sumo_acl.envs import SUMO_ENV_ID
from sumo_acl.ppo.numpy_actor import NumpyActor
from sumo_acl.scenario import load_scenario
from sumo_acl.train.collect import DrawPlan
from sumo_acl.train.workers import WorkerPool

# Runs in a fresh process, so that the counts are not disturbed by other tests.
COUNTS = """
import json, os, threading, gymnasium as gym, sumo_acl
import libsumo, highway_env  # imported first: a module import may open files or threads
def counts():
    return [len(os.listdir("/proc/self/fd")), len(os.listdir("/proc/self/task")),
            threading.active_count()]
out = {"before": counts()}
for env_id in (sumo_acl.SUMO_ENV_ID, sumo_acl.HIGHWAY_ENV_ID) * 2:
    env = gym.make(env_id)
    env.reset(seed=0, options={"n_sv": 3})
    env.step(1)
    out.setdefault("open", []).append(counts())
    env.close()
    out.setdefault("closed", []).append(counts())
print(json.dumps(out))
"""


def test_close_leaves_no_file_handle_or_thread() -> None:
    proc = subprocess.run(
        [sys.executable, "-c", COUNTS], capture_output=True, text=True, check=True, timeout=300
    )
    counts = json.loads(proc.stdout)
    assert all(c == counts["before"] for c in counts["closed"]), counts
    # The SUMO env holds a file while open (so the count can see one), and lets it go.
    assert counts["open"][0][0] > counts["before"][0]


def test_worker_pool_close_ends_its_subprocesses() -> None:
    pool = WorkerPool(SUMO_ENV_ID, load_scenario(), [((1, w), (2, w)) for w in range(2)])
    procs = list(pool._procs)
    assert all(p.is_alive() for p in procs)
    shape = pool_obs_size()
    rng = np.random.default_rng(0)
    actor = NumpyActor(
        rng.normal(size=(8, shape)), np.zeros(8), rng.normal(size=(5, 8)), np.zeros(5), "tanh"
    )
    plan = DrawPlan(np.full(7, 1 / 7), ("left", "straight", "right"))
    parts = pool.collect(5, plan, actor)
    assert [p.actions.shape for p in parts] == [(5,), (5,)]
    with pytest.raises(RuntimeError, match=r"^no collection started; start\(\) first$"):
        pool.finish()
    pool.start(5, plan, actor)
    with pytest.raises(RuntimeError, match=r"^the workers are collecting already; finish"):
        pool.start(5, plan, actor)
    # Closed mid-collection (an interrupted run): the workers end at once, parts unread.
    pool.close()
    assert not any(p.is_alive() for p in procs)
    assert mp.active_children() == []
    pool.close()  # twice is fine


def pool_obs_size() -> int:
    from sumo_acl.envs.observation import observation_shape

    return int(np.prod(observation_shape(load_scenario().observation)))


MEMORY = """
import json, gymnasium as gym, sumo_acl
def rss_mb():
    return int(open("/proc/self/statm").read().split()[1]) * 4096 / 2**20
env = gym.make(sumo_acl.SUMO_ENV_ID)
for i in range(1000):  # warm-up: allocators and caches reach their working size
    env.reset(seed=i, options={"n_sv": 6})
    env.step(1)
base = rss_mb()
marks = []
for i in range(10000):
    env.reset(seed=i, options={"n_sv": i % 7})
    env.step(i % 5)
    if i % 2000 == 1999:
        marks.append(rss_mb() - base)
env.close()
print(json.dumps(marks))
"""


@pytest.mark.slow
def test_memory_stays_flat_over_10000_resets() -> None:
    proc = subprocess.run(
        [sys.executable, "-c", MEMORY], capture_output=True, text=True, check=True, timeout=600
    )
    growth = json.loads(proc.stdout)
    # Measured here: 0.0 MB at every mark. A leak of even 1 KB per reset would show 10 MB.
    assert max(growth) < 2.0, growth
