"""Hostile input across every subcommand, scenario field, spec field, network file, policy file,
output path, sweep file and the env's Python API.

Each CLI case asserts exit code 2, exactly one line on stderr that starts ``sumo-acl`` and names
the flag, file or field, no traceback, and that nothing is left behind in its folder. The env
cases assert a one-line ``ValueError`` (or the documented error) and that the env is still
usable afterwards. Everything runs in-process (fast) except the network files SUMO would crash
on, which run as a fresh process.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import torch

import sumo_acl  # noqa: F401  (registers the env ids)
from sumo_acl.cli import main
from sumo_acl.envs import ENV_IDS
from sumo_acl.scenario import Scenario, load_scenario
from sumo_acl.train.records import read_metrics
from sumo_acl.typedconfig import dumps

ROOT = Path(__file__).resolve().parents[1]
if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib


def files_under(folder: Path) -> set[Path]:
    return set(folder.rglob("*"))


def refused(
    argv: list[str], expected: str, capsys: pytest.CaptureFixture[str], where: Path
) -> None:
    """``sumo-acl ARGV`` in this process: exit 2, one line naming ``expected``, nothing left."""
    before = files_under(where)
    try:
        code = main(argv)
    except SystemExit as exit_info:  # argparse's refusal
        code = int(exit_info.code or 0)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("sumo-acl"), err
    assert expected in lines[0], lines[0]
    assert "Traceback" not in err
    left = files_under(where) - before
    assert not left, f"left behind: {sorted(map(str, left))}"


# --- flags of every subcommand ------------------------------------------------------------

FLAGS: list[tuple[list[str], str]] = [
    ([], "required: command"),
    (["fly"], "invalid choice: 'fly'"),
    # train
    *[(["train", "--episodes", v], "argument --episodes") for v in ("x", "0", "-5", "1.5", "")],
    *[(["train", "--seed", v], "argument --seed") for v in ("-1", "4294967296", "abc")],
    *[(["train", "--envs", v], "argument --envs/--workers") for v in ("0", "257", "x")],
    (["train", "--workers", "100000"], "argument --envs/--workers: 100000: must be 1..256"),
    *[(["train", "--checkpoint-every", v], "argument --checkpoint-every") for v in ("0", "x")],
    (["train", "--snapshot-every", "-1"], "argument --snapshot-every"),
    (["train", "--eval-episodes", "-1"], "argument --eval-episodes"),
    (["train", "--method", "ppo"], "argument --method: invalid choice"),
    (["train", "--backend", "carla"], "argument --backend: invalid choice"),
    (["train", "--learner", "rllib"], "argument --learner: invalid choice"),
    (["train", "--traffic", "dense"], "argument --traffic: invalid choice"),
    (["train", "--bogus"], "unrecognized arguments: --bogus"),
    (["train", "--learner", "sb3", "--resume"], "--resume: SB3 runs take no checkpoints"),
    (["train", "--scenario", "nowhere.toml"], "nowhere.toml: no such file"),
    (["train", "--network", "nowhere"], "nowhere: no such folder"),
    # evaluate
    (["evaluate"], "one of the arguments --policy --snapshots --driver is required"),
    (["evaluate", "--driver", "keep"], "--out: give the output folder"),
    (["evaluate", "--driver", "fast"], "argument --driver: invalid choice"),
    (["evaluate", "--driver", "keep", "--policy", "p.pt"], "not allowed with argument"),
    *[
        (["evaluate", "--driver", "keep", "--episodes", v, "--out", "o"], "argument --episodes")
        for v in ("0", "x")
    ],
    (["evaluate", "--driver", "keep", "--seed", "-1", "--out", "o"], "argument --seed"),
    *[
        (["evaluate", "--driver", "keep", "--jobs", v, "--out", "o"], "argument --jobs")
        for v in ("0", "257")
    ],
    *[
        (["evaluate", "--driver", "keep", "--n-sv", v, "--out", "o"], f"--n-sv {v!r}")
        for v in ("7", "3-1", "a", "", "0-9", "1,,2")
    ],
    (["evaluate", "--driver", "keep", "--split", "train", "--out", "o"], "argument --split"),
    (["evaluate", "--driver", "keep", "--traffic", "x", "--out", "o"], "argument --traffic"),
    (["evaluate", "--driver", "keep", "--backend", "carla", "--out", "o"], "argument --backend"),
    (["evaluate", "--driver", "keep", "--ego-arm", "Q", "--out", "o"], "--ego-arm 'Q'"),
    (["evaluate", "--snapshots", "r", "--out", "o"], "--out: --snapshots writes RUN_DIR"),
    (["evaluate", "--snapshots", "r", "--split", "validation"], "--split: --snapshots tests"),
    (["evaluate", "--policy", "nowhere.pt", "--out", "o"], "policy file nowhere.pt: not found"),
    # network generate and family
    (["network"], "required: network_command"),
    (["network", "generate"], "the following arguments are required: --out"),
    (["network", "generate", "--lanes", "two", "--out", "n"], "argument --lanes"),
    (["network", "generate", "--lanes", "0", "--out", "n"], "lanes = 0"),
    (["network", "generate", "--arm-length", "-5", "--out", "n"], "arm_length = -5.0"),
    (["network", "generate", "--speed-limit", "0", "--out", "n"], "speed_limit = 0.0"),
    (
        ["network", "generate", "--junction-type", "roundabout", "--out", "n"],
        "junction_type = 'roundabout'",
    ),
    (["network", "generate", "--name", "../x", "--out", "n"], "'../x'"),
    *[
        (["network", "generate", "--arms", v, "--out", "n"], "--arms")
        for v in ("E", "E:x", "E:0:x", ":0", "E:0,W:180", "E:0,E:90,W:180", "E:0:1:2", "")
    ],
    (["network", "generate", "--spec", "nowhere.toml", "--out", "n"], "nowhere.toml"),
    *[
        (["network", "family", "--count", v, "--out", "f"], "argument --count")
        for v in ("0", "10001", "x", "100000000")
    ],
    (["network", "family", "--count", "2", "--seed", "-1", "--out", "f"], "argument --seed"),
    (["network", "family", "--count", "2"], "the following arguments are required: --out"),
    (["network", "family", "--count", "2", "--spec", "no.toml", "--out", "f"], "no.toml"),
    # compare, reward-audit, sweep, demo, describe
    (["compare", "--out", "r"], "the following arguments are required: RUN_OR_EVAL_DIR"),
    (["compare", "nowhere"], "the following arguments are required: --out"),
    (["compare", "nowhere", "--out", "r"], "nowhere"),
    (["compare", ".", "--out", "r", "--timings", "no.txt"], "--timings no.txt: not found"),
    (["reward-audit", "--episodes", "0"], "argument --episodes"),
    (["reward-audit", "--backend", "carla"], "carla"),
    (["reward-audit", "--n-sv", "9"], "--n-sv '9'"),
    (["reward-audit", "--seed", "-3"], "argument --seed"),
    (["sweep"], "the following arguments are required: --config"),
    (["sweep", "--config", "s.toml", "--ray-cpus", "0"], "argument --ray-cpus"),
    (["demo", "--seed", "-1"], "argument --seed"),
    (["describe", "--scenario", "nowhere.toml"], "nowhere.toml: no such file"),
    (["describe", "--scenario", "/dev/zero"], "/dev/zero: not a regular file"),
    (["network", "generate", "--name", "abc\n", "--out", "n"], "name = 'abc\\n': must be letters"),
    (["demo", "--scenario", "missing.toml", "--out", "d"], "missing.toml: no such file"),
    (["evaluate", "--driver", "keep", "--out", "/proc/self"], "a symbolic link"),
    (["evaluate", "--driver", "keep", "--out", "/proc/1"], "holds other files than"),
    (["train", "--out", "/proc/self/fd"], "--out /proc/self/fd"),
    # D9: the reward audit on a junction family named no family
    (["reward-audit", "--scenario", str(ROOT / "scenarios" / "family.toml"), "--episodes", "1",
      "--backend", "highway"], "a junction family; the gap drivers (and the reward audit)"),
    # C17: more arms than a junction here has, and arms the junction eats up
    (["network", "generate", "--arms", ",".join(f"A{i}:{30 * i}" for i in range(12)), "--out",
      "n"], "arms: 12 given; a junction here has at most 8"),
    (["network", "generate", "--arms", ",".join(f"A{i}:{45 * i}" for i in range(8)),
      "--arm-length", "30", "--out", "n"], "m of it (at least 10 m needed)"),
    (["network", "generate", "--name", "n" * 300, "--out", "n"], "300 characters; at most 64"),
]  # fmt: skip


@pytest.mark.parametrize(("argv", "expected"), FLAGS, ids=[" ".join(a) or "-" for a, _ in FLAGS])
def test_bad_flags(
    argv: list[str],
    expected: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    refused(argv, expected, capsys, tmp_path)


# --- every scenario field -------------------------------------------------------------------


def _leaves(cls: type, prefix: str = "") -> list[tuple[str, Any, dict[str, float]]]:
    """Every setting of a scenario: (dotted name, type, bounds)."""
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        if dataclasses.is_dataclass(tp):
            out += _leaves(tp, f"{prefix}{f.name}.")  # type: ignore[arg-type]
        else:
            out.append((f"{prefix}{f.name}", tp, dict(f.metadata.get("bounds", {}))))
    return out


def _bad_values(tp: Any, bounds: dict[str, float]) -> list[Any]:
    """A value of the wrong type for ``tp``, and values just outside its bounds."""
    origin = typing.get_origin(tp)
    if tp is bool:
        values: list[Any] = ["yes"]
    elif tp in (int, float):
        values = ["many"]
    elif origin is typing.Literal:
        values = ["nope"]
    elif tp is str:
        values = [7]
    elif origin is tuple:
        values = ["x"]
    else:
        values = [{"a": 1}]
    is_int = tp is int
    for key, limit in bounds.items():
        if origin is tuple:
            continue  # element bounds: a bad element is covered by the type case
        step = 1 if is_int else (abs(limit) * 0.5 or 0.5)
        if key in ("ge", "gt"):
            values.append(int(limit) - 1 if is_int else (limit if key == "gt" else limit - step))
        else:
            values.append(int(limit) + 1 if is_int else (limit if key == "lt" else limit + step))
    return values


def _toml(data: dict[str, Any], prefix: str = "") -> str:
    """A TOML text of nested tables of scalars and lists (JSON's spelling is TOML's there)."""
    scalars = "".join(
        f"{k} = {json.dumps(v)}\n" for k, v in data.items() if not isinstance(v, dict)
    )
    text = f"[{prefix}]\n{scalars}" if prefix else scalars
    for k, v in data.items():
        if isinstance(v, dict):
            text += "\n" + _toml(v, f"{prefix}.{k}" if prefix else k)
    return text


PAPER: dict[str, Any] = tomllib.loads(dumps(load_scenario()))
FIELD_CASES = [
    (name, value)
    for name, tp, bounds in _leaves(Scenario)
    for value in _bad_values(tp, bounds)
    if not (isinstance(value, float) and math.isinf(value))
]


def _with(name: str, value: Any) -> dict[str, Any]:
    data = json.loads(json.dumps(PAPER))
    *path, leaf = name.split(".")
    table = data
    for part in path:
        table = table[part]
    table[leaf] = value
    return data


@pytest.mark.parametrize(("name", "value"), FIELD_CASES, ids=[f"{n}={v!r}" for n, v in FIELD_CASES])
def test_bad_scenario_fields(
    name: str, value: Any, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "scenario.toml"
    path.write_text(_toml(_with(name, value)))
    argv = ["evaluate", "--driver", "keep", "--scenario", str(path), "--episodes", "1",
            "--n-sv", "0", "--no-progress", "--out", str(tmp_path / "out")]  # fmt: skip
    refused(argv, name, capsys, tmp_path)


SCENARIO_TEXT_CASES = [
    ("[ppo]\nunknown_key = 1\n", "unknown_key"),
    ("[nowhere]\nx = 1\n", "nowhere"),
    ("[ppo\n", "not valid TOML"),
    ("x = " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
    ("", "missing"),
    ("\udcff", "not UTF-8"),
]


@pytest.mark.parametrize(("text", "expected"), SCENARIO_TEXT_CASES)
def test_bad_scenario_files(
    text: str, expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "scenario.toml"
    path.write_bytes(text.encode("utf-8", "surrogateescape"))
    refused(["describe", "--scenario", str(path)], expected, capsys, tmp_path)


@pytest.mark.parametrize(
    ("name", "value", "expected"),
    [
        ("traffic.n_sv_min", 5, "n_sv_min"),  # above n_sv_max = 4 below
        ("network.dir", "nowhere", "nowhere: no such folder"),
        ("ego.start_speed_index", 9, "start_speed_index"),
        ("traffic.spawn_speed", [4.0, 15.0], "above the network's speed limit"),
        # C6: a start range wholly beyond the 89 m approaches was clamped without a word
        ("traffic.spawn_distance", [90.0, 95.0], "every start lies beyond arm E's approach"),
        ("ego.start_distance", [89.5, 95.0], "ego.start_distance = [89.5, 95.0]: every start"),
    ],
)
def test_scenario_values_that_only_the_network_or_other_fields_refuse(
    name: str, value: Any, expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = _with(name, value)
    if name == "traffic.n_sv_min":
        data["traffic"]["n_sv_max"] = 4
    path = tmp_path / "scenario.toml"
    path.write_text(_toml(data))
    argv = ["evaluate", "--driver", "keep", "--scenario", str(path), "--episodes", "1",
            "--n-sv", "0", "--no-progress", "--out", str(tmp_path / "out")]  # fmt: skip
    refused(argv, expected, capsys, tmp_path)


# --- every junction spec field ---------------------------------------------------------------


def _spec_cases() -> list[tuple[str, Any]]:
    from sumo_acl.netgen.spec import JunctionSpec

    hints = typing.get_type_hints(JunctionSpec)
    cases = []
    for f in dataclasses.fields(JunctionSpec):
        if f.name == "arms":
            continue
        for value in _bad_values(hints[f.name], dict(f.metadata.get("bounds", {}))):
            cases.append((f.name, value))
    arms: list[Any] = [
        "x",
        [],
        [{"name": "E", "angle": 0.0}],  # one arm: no junction
        [{"name": "E", "angle": 0.0}, {"name": "E", "angle": 90.0}],  # a name twice
        [{"name": "E", "angle": 0.0}, {"name": "W", "angle": 0.0}],  # an angle twice
        [{"name": "E", "angle": "x"}, {"name": "W", "angle": 180.0}],
        [{"name": "E", "angle": 0.0, "priority": 0}, {"name": "W", "angle": 180.0}],
        [{"name": "E", "angle": 0.0, "speed": 3}, {"name": "W", "angle": 180.0}],
        # D5: a name with a final newline passed the check ("$" matches before it)
        [
            {"name": "E\n", "angle": 0.0},
            {"name": "W", "angle": 180.0},
            {"name": "S", "angle": 270.0},
        ],
        [{"name": f"A{i}", "angle": 30.0 * i} for i in range(12)],  # C17: over MAX_ARMS
    ]
    return cases + [("name", "n" * 300)] + [("arms", a) for a in arms]  # D6: a 300-char name


SPEC_CASES = _spec_cases()


@pytest.mark.parametrize(("name", "value"), SPEC_CASES, ids=[f"{n}={v!r}" for n, v in SPEC_CASES])
def test_bad_spec_fields(
    name: str, value: Any, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tomllib.loads((ROOT / "networks" / "cross4" / "spec.toml").read_text())
    spec[name] = value
    scalars = {k: v for k, v in spec.items() if k != "arms"}
    text = "".join(f"{k} = {json.dumps(v)}\n" for k, v in scalars.items())
    if isinstance(spec["arms"], list) and spec["arms"]:
        for arm in spec["arms"]:
            text += "\n[[arms]]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in arm.items())
    else:
        text = f"arms = {json.dumps(spec['arms'])}\n" + text
    path = tmp_path / "spec.toml"
    path.write_text(text)
    refused(
        ["network", "generate", "--spec", str(path), "--out", str(tmp_path / "net")],
        "spec.toml" if name != "arms" else "arms",
        capsys,
        tmp_path,
    )


# --- network files SUMO reads (a fresh process: a SUMO crash must not take the tests down) ---

NETWORK_CASES = [
    ("junction.net.xml", "no connections", "no connection through the junction"),
    ("junction.net.xml", "<net><edge id=", "not valid XML"),
    ("junction.net.xml", "", "not valid XML"),
    ("junction.net.xml", "<routes/>", "root element <routes>, expected <net>"),
    ("junction.net.xml", '<net><edge id="S_in"/></net>', "edges E_in"),
    ("junction.rou.xml", "<routes>", "junction.rou.xml: not valid XML"),
    ("junction.rou.xml", "<routes/>", "the routes E_N, E_W, E_S"),
    ("junction.sumocfg", "<net/>", "root element <net>, expected <configuration>"),
    ("spec.toml", "lanes = 'two'\n", "spec.toml"),
    ("spec.toml", None, "missing spec.toml"),
    ("junction.net.xml", None, "missing junction.net.xml"),
    # A6: the sumocfg loads another network than the one checked
    ("junction.sumocfg", "s/junction.net.xml/..\\/other\\/junction.net.xml/",
     "<net-file> is '../other/junction.net.xml', expected 'junction.net.xml'"),
    ("junction.sumocfg", "s/ *<route-files[^>]*>//", "<route-files> is None"),
    # C10: spec.toml out of step with the net SUMO drives on
    ("spec.toml", "s/arm_length = 100.0/arm_length = 120.0/", "arm E 100.00 m long, spec 120 m"),
    ("spec.toml", "s/speed_limit = 13.89/speed_limit = 11.0/", "speed 13.89, spec speed_limit 11"),
    ("spec.toml", 's/junction_type = "priority"/junction_type = "allway_stop"/',
     "junction type 'priority', spec 'allway_stop'"),
]  # fmt: skip


@pytest.mark.parametrize(("file", "content", "expected"), NETWORK_CASES)
def test_bad_network_files(file: str, content: str | None, expected: str, tmp_path: Path) -> None:
    network = tmp_path / "net"
    shutil.copytree(ROOT / "networks" / "cross4", network)
    if content is None:
        (network / file).unlink()
    elif content == "no connections":  # parses; SUMO 1.28 died of SIGSEGV on it
        text = (network / file).read_text()
        (network / file).write_text(re.sub(r"\s*<connection [^>]*/>", "", text))
    elif content.startswith("s/"):  # an edit, as sed's s/pattern/replacement/
        pattern, replacement = re.split(r"(?<!\\)/", content[2:])[:2]
        text = (network / file).read_text()
        edited = re.sub(pattern, replacement.replace("\\/", "/"), text)
        assert edited != text, content
        (network / file).write_text(edited)
    else:
        (network / file).write_text(content)
    before = files_under(tmp_path)
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    proc = subprocess.run(
        [sys.executable, "-c", code, "evaluate", "--driver", "keep", "--network", str(network),
         "--episodes", "1", "--n-sv", "0", "--no-progress", "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert proc.returncode == 2 and len(lines) == 1 and expected in lines[0], proc.stderr
    assert files_under(tmp_path) == before


# --- policy and model files -----------------------------------------------------------------


def _policy_payload(kind: str, path: Path) -> None:
    from sumo_acl.envs.observation import observation_shape
    from sumo_acl.ppo import save_policy
    from sumo_acl.ppo.policy import Actor, PolicyShape

    shape = observation_shape(load_scenario().observation)
    actor = Actor(PolicyShape(shape, 5, 8, "tanh"), torch.Generator().manual_seed(0))
    if kind == "nan":
        with torch.no_grad():
            actor.net[0].weight[0, 0] = float("nan")
        save_policy(actor, path)
    elif kind in ("gelu", "hidden 'big'"):
        save_policy(actor, path)
        payload = torch.load(path, weights_only=True)
        payload.update({"activation": "gelu"} if kind == "gelu" else {"hidden": "big"})
        torch.save(payload, path)
    elif kind == "other shape":
        save_policy(Actor(PolicyShape((3, 6), 5, 8, "tanh"), torch.Generator()), path)
    elif kind == "a dict":
        torch.save({"hello": 1}, path)
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "text":
        path.write_text("not a policy")
    elif kind == "a folder":
        path.mkdir()
    elif kind == "zip text":
        path.write_text("PK not a zip")
    elif kind == "zip without policy":
        import zipfile

        with zipfile.ZipFile(path, "w") as z:
            z.writestr("data", "{}")


POLICY_CASES = [
    ("nan", "policy.pt", "non-finite weights (NaN or inf) in net.0.weight"),
    ("other shape", "policy.pt", "the env has observation"),
    ("gelu", "policy.pt", "activation = 'gelu': allowed: 'tanh', 'relu'"),
    ("hidden 'big'", "policy.pt", "hidden = 'big': not a positive integer"),
    ("a dict", "policy.pt", "policy file"),
    ("empty", "policy.pt", "policy file"),
    ("text", "policy.pt", "policy file"),
    ("a folder", "policy.pt", "a folder; give its policy.pt"),
    ("zip text", "model.zip", "not a readable stable-baselines3 .zip"),
    ("zip without policy", "model.zip", "a .zip without an SB3 policy"),
    ("a folder", "model.zip", "a folder; give its model .zip"),
]


@pytest.mark.parametrize(("kind", "name", "expected"), POLICY_CASES)
def test_bad_policy_files(
    kind: str, name: str, expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / name
    _policy_payload(kind, path)
    argv = ["evaluate", "--policy", str(path), "--episodes", "1", "--n-sv", "0",
            "--no-progress", "--out", str(tmp_path / "out")]  # fmt: skip
    refused(argv, expected, capsys, tmp_path)


# --- output paths ---------------------------------------------------------------------------

COMMANDS: dict[str, Callable[[str], list[str]]] = {
    "evaluate": lambda out: [
        "evaluate",
        "--driver",
        "keep",
        "--episodes",
        "1",
        "--n-sv",
        "0",
        "--no-progress",
        "--out",
        out,
    ],
    "train": lambda out: [
        "train",
        "--episodes",
        "2",
        "--eval-episodes",
        "0",
        "--no-progress",
        "--out",
        out,
    ],
    "network family": lambda out: ["network", "family", "--count", "1", "--out", out],
    "network generate": lambda out: ["network", "generate", "--out", out],
    "compare": lambda out: [
        "compare",
        str(ROOT / "results" / "generalization" / "drivers"),
        "--no-trace",
        "--out",
        out,
    ],
}
OUT_CASES = [
    (command, kind)
    for command in COMMANDS
    for kind in (
        "a file",
        "through a file",
        "/dev/null",
        "a foreign folder",
        "hidden files only",
        "a symlink",
        "a dangling symlink",
        "empty",
    )
    if not (
        kind in ("a foreign folder", "hidden files only")
        and command in ("compare", "network generate")
    )
]


@pytest.mark.parametrize(("command", "kind"), OUT_CASES)
def test_bad_out(
    command: str, kind: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "blocker"
    blocker.write_text("mine")
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    hidden = tmp_path / "repo"
    (hidden / ".git").mkdir(parents=True)
    (hidden / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (hidden / ".env").write_text("SECRET=1\n")
    (tmp_path / "link").symlink_to(foreign)
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    out = {
        "a file": str(blocker),
        "through a file": str(blocker / "out"),
        "/dev/null": "/dev/null",
        "a foreign folder": str(foreign),
        "hidden files only": str(hidden),
        "a symlink": str(tmp_path / "link"),
        "a dangling symlink": str(tmp_path / "dangling"),
        "empty": "",
    }[kind]
    expected = {
        "a file": "exists and is not a folder",
        "through a file": "is a file, not a folder",
        "/dev/null": "exists and is not a folder",
        "a foreign folder": "holds other files than",
        "hidden files only": "holds other files than",
        "a symlink": "a symbolic link; give the folder itself",
        "a dangling symlink": "a symbolic link; give the folder itself",
        "empty": "--out '.': give a folder of its own",
    }[kind]
    if command == "train" and kind in ("a foreign folder", "hidden files only"):
        expected = "not empty; pass --resume to continue it, or another --out"
    refused(COMMANDS[command](out), expected, capsys, tmp_path)
    assert blocker.read_text() == "mine" and (foreign / "notes.txt").read_text() == "keep me"
    assert (hidden / ".git" / "HEAD").is_file() and (hidden / ".env").is_file()
    assert sorted(p.name for p in hidden.iterdir()) == [".env", ".git"]  # no run.lock either


# --- sweep files ----------------------------------------------------------------------------

SWEEP = """
out = "sweep"
scenarios = ["SCENARIO"]
retries = 1

[train]
methods = ["fixed-ppo"]
seeds = [4]
backends = ["sumo"]
episodes = 2
checkpoint_every = 1

[evaluate]
backends = ["sumo"]
episodes = 1
n_sv = [0]
seed = 0
ssm = false
"""
SWEEP_CASES = [
    (("", ""), None, "[train] must name methods, seeds, episodes"),
    (('methods = ["fixed-ppo"]\n', ""), None, "[train] must name methods"),
    (('methods = ["fixed-ppo"]', 'methods = ["ppo"]'), None, "train.methods[0]"),
    (("seeds = [4]", "seeds = [-1]"), None, "train.seeds"),
    (("seeds = [4]", "seeds = []"), None, "train.seeds: empty"),
    (('backends = ["sumo"]\nepisodes = 2', 'backends = ["carla"]\nepisodes = 2'), None,
     "train.backends[0]"),
    (("episodes = 2", "episodes = 0"), None, "train.episodes = 0"),
    (("retries = 1", "retries = 1000"), None, "retries = 1000"),
    (("retries = 1", "retry = 1"), None, "retry"),
    (("n_sv = [0]", "n_sv = [8]"), None, "evaluate.n_sv"),
    (("SCENARIO", "nowhere.toml"), None, "nowhere.toml: no such file"),
    (("SCENARIO", "bad.toml"), "[ppo]\ngamma = 7.0\n", "ppo.gamma = 7.0"),
    (("checkpoint_every = 1", 'checkpoint_every = 1\nhighway_methods = ["rd-acppo-lp"]'), None,
     "train.highway_methods"),
    # D10: the same run twice, an out that is a file, an unbounded episode count
    (('methods = ["fixed-ppo"]', 'methods = ["fixed-ppo", "fixed-ppo"]'), None,
     "train.methods = ['fixed-ppo', 'fixed-ppo']: 'fixed-ppo' given twice"),
    (("seeds = [4]", "seeds = [4, 5, 4]"), None, "train.seeds = [4, 5, 4]: 4 given twice"),
    (("n_sv = [0]", "n_sv = [0, 0]"), None, "evaluate.n_sv = [0, 0]: 0 given twice"),
    (('out = "sweep"', 'out = "sweep.toml/runs"'), None, "sweep.toml is a file, not a folder"),
    (("episodes = 2", "episodes = 100000000"), None, "train.episodes = 100000000: must be <="),
]  # fmt: skip


@pytest.mark.parametrize(("change", "bad", "expected"), SWEEP_CASES)
def test_bad_sweep_files(
    change: tuple[str, str],
    bad: str | None,
    expected: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    pytest.importorskip("ray")
    (tmp_path / "ok.toml").write_text((ROOT / "scenarios" / "paper.toml").read_text().replace(
        'dir = "../networks/cross4"', f'dir = "{ROOT / "networks" / "cross4"}"'))  # fmt: skip
    if bad is not None:
        (tmp_path / "bad.toml").write_text(bad)
    text = SWEEP.replace("SCENARIO", "ok.toml") if change[0] != "SCENARIO" else SWEEP
    text = text.replace(*change) if change[0] else ""
    path = tmp_path / "sweep.toml"
    path.write_text(text)
    refused(["sweep", "--config", str(path)], expected, capsys, tmp_path)


def test_a_sweep_on_an_unreachable_ray_address(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """D10: ray.init waited minutes on an address where nothing listens."""
    pytest.importorskip("ray")
    (tmp_path / "ok.toml").write_text((ROOT / "scenarios" / "paper.toml").read_text().replace(
        'dir = "../networks/cross4"', f'dir = "{ROOT / "networks" / "cross4"}"'))  # fmt: skip
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP.replace("SCENARIO", "ok.toml"))
    start = time.monotonic()
    refused(["sweep", "--config", str(path), "--ray-address", "127.0.0.1:1"],
            "--ray-address 127.0.0.1:1: nothing answers there", capsys, tmp_path)  # fmt: skip
    refused(["sweep", "--config", str(path), "--ray-address", "nowhere"],
            "--ray-address 'nowhere': give HOST:PORT", capsys, tmp_path)  # fmt: skip
    assert time.monotonic() - start < 30


# --- the env's Python API: refused calls, and the env usable afterwards -------------------

RESET_OPTIONS: list[tuple[Any, str]] = [
    ({"n_sv": 7}, "reset option n_sv = 7: must be in 0..6"),
    ({"n_sv": -1}, "reset option n_sv = -1"),
    ({"n_sv": "3"}, "reset option n_sv = '3'"),
    ({"n_sv": 2.0}, "reset option n_sv = 2.0"),
    ({"n_sv": True}, "reset option n_sv = True"),
    ({"task": "u-turn"}, "reset option task = 'u-turn'"),
    ({"task": 1}, "reset option task = 1"),
    ({"colour": "red"}, "reset options ['colour']: unknown"),
    ({"network": "elsewhere"}, "network"),
    ([("n_sv", 2)], "reset options [('n_sv', 2)]: must be a dict (keys: n_sv, task, network)"),
    ("n_sv=2", "reset options 'n_sv=2': must be a dict"),
]
ACTIONS_BAD: list[Any] = [5, -1, 1.5, "a", None, np.array([1, 2]), [1], np.float64(1.0)]


@pytest.fixture(params=sorted(ENV_IDS))
def env(request: pytest.FixtureRequest) -> Any:
    made = gym.make(ENV_IDS[request.param])
    yield made
    made.close()


def _usable(env: Any) -> None:
    obs, _ = env.reset(seed=3, options={"n_sv": 1})
    assert env.observation_space.contains(obs)
    obs, reward, *_ = env.step(1)
    assert env.observation_space.contains(obs) and np.isfinite(reward)


@pytest.mark.parametrize(("options", "expected"), RESET_OPTIONS)
def test_a_refused_reset_leaves_the_env_usable(env: Any, options: Any, expected: str) -> None:
    with pytest.raises(ValueError, match=None) as err:
        env.reset(seed=0, options=options)
    assert expected in str(err.value) and "\n" not in str(err.value)
    _usable(env)


@pytest.mark.parametrize("action", ACTIONS_BAD, ids=repr)
def test_a_refused_step_leaves_the_env_usable(env: Any, action: Any) -> None:
    env.reset(seed=1, options={"n_sv": 2})
    with pytest.raises(ValueError, match=r"^action .*: not in Discrete\(5\); allowed: 0 lane_left"):
        env.step(action)
    obs, reward, *_ = env.step(1)  # the same episode goes on
    assert env.observation_space.contains(obs) and np.isfinite(reward)


@pytest.mark.parametrize("backend", sorted(ENV_IDS))
def test_make_step_close_in_every_order(backend: str) -> None:
    env = gym.make(ENV_IDS[backend])
    with pytest.raises(gym.error.ResetNeeded):
        env.step(1)
    _usable(env)
    env.close()
    env.close()  # twice: nothing
    for call in (lambda: env.reset(seed=0), lambda: env.unwrapped.step(1)):
        with pytest.raises(RuntimeError, match="the env is closed"):
            call()
    with pytest.raises(ValueError, match="render_mode 'vr'"):
        gym.make(ENV_IDS[backend], render_mode="vr")
    with pytest.raises(FileNotFoundError, match=r"nowhere\.toml: no such file"):
        gym.make(ENV_IDS[backend], scenario="nowhere.toml")


def test_a_resume_whose_run_toml_is_gone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario_file = tmp_path / "tiny.toml"
    scenario_file.write_text(dumps(load_scenario()))
    out = tmp_path / "run"
    argv = ["train", "--scenario", str(scenario_file), "--episodes", "2", "--eval-episodes", "0",
            "--no-progress", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    (out / "run.toml").unlink()
    capsys.readouterr()
    refused([*argv, "--resume"], "has a checkpoint but no run.toml", capsys, tmp_path)


def test_a_family_folder_for_network(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """train --network takes a family (each episode draws a member); evaluate tests one network
    at a time and says so in one line (it said "missing spec.toml")."""
    family = ROOT / "networks" / "families" / "heldout"
    run = tmp_path / "run"
    argv = ["train", "--network", str(family), "--episodes", "3", "--eval-episodes", "0",
            "--no-progress", "--out", str(run)]  # fmt: skip
    assert main(argv) == 0
    assert len(read_metrics(run / "metrics.csv")) == 3
    capsys.readouterr()
    argv = ["evaluate", "--driver", "keep", "--network", str(family), "--episodes", "1",
            "--no-progress", "--out", str(tmp_path / "e")]  # fmt: skip
    refused(argv, "a junction family; evaluate on one network at a time", capsys, tmp_path)


def test_an_evaluation_killed_midway_leaves_the_old_folder_whole(tmp_path: Path) -> None:
    """SIGKILL during evaluate over an earlier evaluation: the earlier one stays, whole, and the
    next evaluate clears what the killed one left."""
    out = tmp_path / "e"
    argv = ["evaluate", "--driver", "keep", "--backend", "highway", "--n-sv", "0",
            "--no-progress", "--out", str(out)]  # fmt: skip
    assert main([*argv, "--episodes", "1"]) == 0
    old = {p.name: p.read_bytes() for p in out.iterdir()}
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    proc = subprocess.Popen(
        [sys.executable, "-c", code, *argv, "--episodes", "400"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".e.new-*")) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)  # well into its episodes
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert {p.name: p.read_bytes() for p in out.iterdir()} == old
    assert list(tmp_path.glob(".e.new-*"))  # the killed build, hidden beside
    assert main([*argv, "--episodes", "2"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e"]
    assert len((out / "episodes.csv").read_text().splitlines()) == 3


def test_a_failed_build_leaves_the_old_folder(tmp_path: Path) -> None:
    from sumo_acl.atomic import FolderSwap

    out = tmp_path / "f"
    out.mkdir()
    (out / "a").write_text("old")
    swap = FolderSwap(out)
    (swap.tmp / "a").write_text("new")
    swap.discard()
    assert (out / "a").read_text() == "old" and sorted(tmp_path.iterdir()) == [out]
    swap = FolderSwap(out)
    (swap.tmp / "b").write_text("new")
    swap.commit()
    swap.discard()  # after commit: nothing
    assert sorted(p.name for p in out.iterdir()) == ["b"] and sorted(tmp_path.iterdir()) == [out]


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Path]:
    """A scenario file and two finished 3-episode runs of different methods."""
    root = tmp_path_factory.mktemp("runs")
    scenario_file = root / "tiny.toml"
    scenario_file.write_text(dumps(load_scenario()))
    folders = []
    for method in ("rd-acppo-exp", "fixed-ppo"):
        out = root / method
        argv = ["train", "--scenario", str(scenario_file), "--method", method, "--episodes",
                "3", "--eval-episodes", "0", "--no-progress", "--out", str(out)]  # fmt: skip
        assert main(argv) == 0
        folders.append(out)
    return scenario_file, folders[0], folders[1]


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ("another method's", "another run's (its settings are not those of"),
        ("another seed's", "another run's (its settings are not those of"),
        ("an older one of another method", "does not fit this run (no 'weights')"),
        ("a bare version", "not a run's checkpoint (no ppo, curriculum, episodes"),
        ("a list", "not a run's checkpoint (a list)"),  # D3: an AttributeError traceback
        ("episodes 'x'", "not a run's checkpoint (episodes = 'x')"),  # D3: named no file
    ],
)
def test_a_checkpoint_of_another_run_is_refused(
    two_runs: tuple[Path, Path, Path],
    change: str,
    expected: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    scenario_file, exp, fixed = two_runs
    run = tmp_path / "run"
    shutil.copytree(exp, run)
    (run / "run.lock").unlink(missing_ok=True)
    argv = ["train", "--scenario", str(scenario_file), "--episodes", "6", "--eval-episodes",
            "0", "--no-progress", "--out", str(run), "--resume"]  # fmt: skip
    if change == "another seed's":
        seed5 = tmp_path / "seed5"
        assert main([*argv[:-3], "--out", str(seed5), "--seed", "5"]) == 0
        shutil.copy2(seed5 / "checkpoint.pt", run / "checkpoint.pt")
        shutil.rmtree(seed5)
        capsys.readouterr()
    elif change == "a bare version":
        torch.save({"version": 2}, run / "checkpoint.pt")
    elif change == "a list":
        torch.save([1, 2], run / "checkpoint.pt")
    elif change == "episodes 'x'":
        state = torch.load(run / "checkpoint.pt", weights_only=True)
        torch.save({**state, "episodes": "x"}, run / "checkpoint.pt")
    else:
        state = torch.load(fixed / "checkpoint.pt", weights_only=True)
        if change.startswith("an older"):
            del state["run"]  # as checkpoints before 2026-12-24
            state["curriculum"] = {"rng": state["curriculum"]["rng"]}
        torch.save(state, run / "checkpoint.pt")
    before = (run / "metrics.csv").read_bytes()
    refused(argv, expected, capsys, tmp_path / "nothing")
    assert (run / "metrics.csv").read_bytes() == before


def test_a_rollout_worker_s_error_is_one_line_without_its_traceback() -> None:
    """Bad input met inside a rollout worker is said in its own words; any other error names
    its type; neither quotes the worker's traceback (it was inside the one line)."""
    import multiprocessing as mp

    from sumo_acl.train.workers import WorkerPool

    here, there = mp.Pipe()
    there.send(("error", ("ValueError", "placement: 6 SVs do not fit", "Traceback (most...")))
    with pytest.raises(ValueError) as err:
        WorkerPool._receive(here)
    assert str(err.value) == "placement: 6 SVs do not fit"
    there.send(("error", ("ZeroDivisionError", "division by zero", "Traceback (most...")))
    with pytest.raises(RuntimeError) as failed:
        WorkerPool._receive(here)
    assert str(failed.value) == (
        "a training env failed: ZeroDivisionError: division by zero (train with --envs 1 to see "
        "where)"
    )


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("method = 7", "train.method = 7: not a str"),
        ('method = "ppo"', "train.method = 'ppo': not a method"),
        ("seed = 'zero'", "train.seed = 'zero': not a int"),
        ('train = "x"', "[train] and [network] must be tables"),
    ],
)
def test_a_hand_edited_run_toml_is_one_line(
    two_runs: tuple[Path, Path, Path],
    line: str,
    expected: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A run.toml edited by hand is named in one line, not written into eval.toml (C15, A3)."""
    _, exp, _ = two_runs
    run = tmp_path / "run"
    shutil.copytree(exp, run)
    text = (run / "run.toml").read_text()
    if line.startswith("train ="):
        text = re.sub(r"\[train\]\n(?:[^\[\n][^\n]*\n)*", 'train = "x"\n', text, count=1)
    else:
        key = line.split(" =")[0]
        text = re.sub(rf"(?m)^{key} = .*$", line, text, count=1)
    (run / "run.toml").write_text(text)
    argv = ["evaluate", "--policy", str(run / "policy.pt"), "--episodes", "1", "--n-sv", "0",
            "--no-progress", "--out", str(tmp_path / "e")]  # fmt: skip
    refused(argv, expected, capsys, tmp_path / "nothing")


# --- round two (reports/2026-12-24-hostile-sweep.md) ---------------------------------------

HUGE_VALUES = [
    ("curriculum.lp_window", 99999999999999999999, "must be <= 10000000"),  # A7
    ("curriculum.n_mab", 2**70, "must be <= 10000000"),
    ("reward.alpha1", 1e308, "reward.alpha1 = 1e+308: must be <= 1000.0"),  # C3
    ("reward.alpha3", -1e300, "reward.alpha3 = -1e+300: must be >= -1000.0"),
    ("reward.hard_braking", -1e300, "must be >= -1000.0"),
    ("ppo.entropy_coef", 1e300, "ppo.entropy_coef = 1e+300: must be <= 1.0"),  # C4
    ("ppo.max_grad_norm", 1e300, "ppo.max_grad_norm = 1e+300: must be <= 100.0"),
    ("observation.position_scale", 1e-300, "must be >= 1.0"),  # C5
    ("observation.velocity_scale", 1e-300, "must be >= 0.1"),
]


@pytest.mark.parametrize(("name", "value", "expected"), HUGE_VALUES)
def test_numbers_a_run_cannot_use_are_refused_at_load(
    name: str, value: Any, expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Values that overflowed a window, a return, the weights or the observation (A7, C3-C5)."""
    path = tmp_path / "scenario.toml"
    path.write_text(_toml(_with(name, value)))
    argv = ["evaluate", "--driver", "keep", "--scenario", str(path), "--episodes", "1",
            "--n-sv", "0", "--no-progress", "--out", str(tmp_path / "out")]  # fmt: skip
    refused(argv, f"{name} = ", capsys, tmp_path)
    refused(["describe", "--scenario", str(path)], expected, capsys, tmp_path)


BUILT_SCENARIOS = [
    ("ppo", "gamma", 7.0, "scenario: ppo.gamma = 7.0: must be <= 1.0"),
    ("reward", "alpha1", 1e308, "scenario: reward.alpha1 = 1e+308: must be <= 1000.0"),
    ("traffic", "length", "x", "scenario: traffic.length = 'x': expected a number"),
    ("observation", "position_scale", 1e-9, "scenario: observation.position_scale = 1e-09"),
]


@pytest.mark.parametrize("backend", sorted(ENV_IDS))
@pytest.mark.parametrize(("table", "field", "value", "expected"), BUILT_SCENARIOS)
def test_a_scenario_built_in_code_is_checked_as_a_file(
    backend: str, table: str, field: str, value: Any, expected: str
) -> None:
    """C16: a Scenario given to gym.make gets the loader's checks (its bounds were unchecked)."""
    scenario = load_scenario()
    part = dataclasses.replace(getattr(scenario, table), **{field: value})
    with pytest.raises(ValueError) as err:
        gym.make(ENV_IDS[backend], scenario=dataclasses.replace(scenario, **{table: part}))
    assert str(err.value).startswith(expected) and "\n" not in str(err.value)
    gym.make(ENV_IDS[backend], scenario=scenario).close()  # the checked one still makes an env


@pytest.mark.parametrize("backend", sorted(ENV_IDS))
@pytest.mark.parametrize("episode", ["never reset", "finished"])
def test_a_closed_env_says_it_is_closed(backend: str, episode: str) -> None:
    """D12: every call after close() says the env is closed (step said "call reset() first")."""
    env = gym.make(ENV_IDS[backend]).unwrapped
    if episode == "finished":
        env.reset(seed=0, options={"n_sv": 0})
        done = False
        while not done:
            *_, terminated, truncated, _ = env.step(4)
            done = terminated or truncated
    env.close()
    for call in (lambda: env.step(1), lambda: env.reset(seed=0), lambda: env.reset(options=[1])):
        with pytest.raises(RuntimeError, match=r"^the env is closed; make a new one$"):
            call()


def test_a_sumo_env_dropped_without_close_frees_the_simulation() -> None:
    """D13: libsumo runs one simulation per process; a dropped env no longer holds it."""
    from sumo_acl.envs import SUMO_ENV_ID

    def dropped() -> None:
        env = gym.make(SUMO_ENV_ID)
        env.reset(seed=0, options={"n_sv": 1})
        env.step(1)

    dropped()
    cycle = gym.make(SUMO_ENV_ID)
    cycle.reset(seed=0)
    cycle.unwrapped.me = cycle  # freed only by the garbage collector
    del cycle
    env = gym.make(SUMO_ENV_ID)
    try:
        _usable(env)
        with pytest.raises(RuntimeError, match="already has one open; close that env first"):
            gym.make(SUMO_ENV_ID)  # an open env still holds it
        _usable(env)
    finally:
        env.close()
    gym.make(SUMO_ENV_ID).close()


FAMILY_SPEC_CASES = [
    ("speed_limit = [10.0, 13.89]", "speed_limit = [0.001, 0.004]",
     "speed_limit[0] = 0.001: must be >= 1.0"),  # C8: the draw rounded to 0.0 m/s
    ('name = "heldout"', f'name = "{"f" * 300}"', "300 characters; at most 59"),  # D6
]  # fmt: skip


@pytest.mark.parametrize(("old", "new", "expected"), FAMILY_SPEC_CASES)
def test_bad_family_specs(
    old: str, new: str, expected: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (ROOT / "networks" / "families" / "heldout.toml").read_text()
    assert old in text
    (tmp_path / "family.toml").write_text(text.replace(old, new))
    argv = ["network", "family", "--spec", str(tmp_path / "family.toml"), "--count", "2",
            "--out", str(tmp_path / "f")]  # fmt: skip
    refused(argv, expected, capsys, tmp_path)


@pytest.mark.parametrize("change", ["deleted", "foreign", "duplicated", "edited", "no header"])
def test_a_family_folder_that_is_not_what_it_draws(
    change: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """C9: a family with a member deleted, added, copied over another or edited trained on
    what was there; family.toml (its count and seed) says which members it has."""
    family = tmp_path / "fam"
    shutil.copytree(ROOT / "networks" / "families" / "heldout", family)
    expected = {
        "deleted": "members heldout-002 missing (family.toml draws 6)",
        "foreign": "cross4 not its members",
        "duplicated": "heldout-001/spec.toml: not the member family.toml draws",
        "edited": "heldout-001/spec.toml: not the member family.toml draws",
        "no header": "family.toml: no first line saying its members' count and seed",
    }[change]
    if change == "deleted":
        shutil.rmtree(family / "heldout-002")
    elif change == "foreign":
        shutil.copytree(ROOT / "networks" / "cross4", family / "cross4")
    elif change == "duplicated":
        shutil.rmtree(family / "heldout-001")
        shutil.copytree(family / "heldout-000", family / "heldout-001")
    elif change == "edited":
        spec = family / "heldout-001" / "spec.toml"
        spec.write_text(re.sub(r"(?m)^lanes = \d", "lanes = 4", spec.read_text()))
    else:
        record = family / "family.toml"
        record.write_text(record.read_text().split("\n", 1)[1])
    argv = ["train", "--network", str(family), "--episodes", "1", "--eval-episodes", "0",
            "--no-progress", "--out", str(tmp_path / "run")]  # fmt: skip
    refused(argv, expected, capsys, tmp_path)


def test_a_killed_network_generate_is_cleared_and_folders_are_readable(tmp_path: Path) -> None:
    """B11: the hidden build a killed generate leaves is removed by the next one; the folders
    it makes have a new folder's mode (mkdtemp's 0700 hid them from other users)."""
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    left = tmp_path / f".n.tmp-{dead.pid}-abc"
    left.mkdir()
    (left / "junction.nod.xml").write_text("<nodes/>")
    alive = tmp_path / f".n.tmp-{os.getpid()}-xyz"  # a build under way: left alone
    alive.mkdir()
    umask = os.umask(0o022)
    try:
        assert main(["network", "generate", "--out", str(tmp_path / "n")]) == 0
        assert main(["network", "family", "--count", "1", "--out", str(tmp_path / "f")]) == 0
    finally:
        os.umask(umask)
    assert sorted(p.name for p in tmp_path.iterdir()) == [alive.name, "f", "n"]
    for folder in (tmp_path / "n", tmp_path / "f", tmp_path / "f" / "family-000"):
        assert folder.stat().st_mode & 0o777 == 0o755, folder


@pytest.fixture(scope="module")
def an_evaluation(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small evaluation folder (the keep driver, highway-env, N_sv 0 and 1, 2 episodes)."""
    out = tmp_path_factory.mktemp("evals") / "keep"
    argv = ["evaluate", "--driver", "keep", "--backend", "highway", "--episodes", "2", "--n-sv",
            "0,1", "--no-progress", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    return out


EPISODE_EDITS = [
    ("n_sv 99", lambda rows: [rows[0], "99" + rows[1][1:], *rows[2:]],
     "line 2: n_sv = 99: must be in 0..6"),
    ("exploded", lambda rows: [rows[0], re.sub(r",(success|collision|timeout|offroad),",
     ",exploded,", rows[1]), *rows[2:]], "line 2: outcome = 'exploded'"),
    ("duplicated", lambda rows: [*rows, rows[-1]], "3 episodes at N_sv = 1 (1 seeds twice)"),
    ("copied in", lambda rows: [*rows, rows[-1].replace(",", "9,", 3).replace("9,", ",", 2)],
     "3 episodes at N_sv = 1; its eval.toml says 2 at N_sv [0, 1]"),
    ("time nan", lambda rows: [rows[0], re.sub(r"^((?:[^,]*,){4})[^,]*", r"\1nan", rows[1]),
     *rows[2:]], "line 2: time = nan, return = "),
    ("cut", lambda rows: [*rows[:-1], rows[-1][:9]], "line 5 is cut short"),
    ("N_sv 2", lambda rows: [rows[0], "2" + rows[1][1:], *rows[2:]],
     "1 episodes at N_sv = 2; its eval.toml says 2 at N_sv [0, 1]"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("kind", "edit", "expected"), EPISODE_EDITS, ids=[k for k, *_ in EPISODE_EDITS]
)
def test_compare_refuses_a_hand_edited_episodes_csv(
    kind: str,
    edit: Callable[[list[str]], list[str]],
    expected: str,
    an_evaluation: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """C11: compare reported nonsense rows (n_sv 99, outcome 'exploded', duplicates, nan)."""
    folder = tmp_path / "e"
    shutil.copytree(an_evaluation, folder)
    rows = (folder / "episodes.csv").read_text().splitlines()
    (folder / "episodes.csv").write_text("\n".join(edit(rows)) + "\n")
    refused(["compare", str(folder), "--no-trace", "--out", str(tmp_path / "r")],
            f"episodes.csv: {expected}", capsys, tmp_path)  # fmt: skip


METRICS_EDITS = [
    ("cut mid-line", lambda t: t[: t.rstrip("\n").rfind(",") ], "line 4 is cut short"),  # A4
    ("nan return", lambda t: re.sub(r"(?m)^(0,0,\d,\w+,\w+,)[^,]*", r"\1nan", t),
     "line 2: return = 'nan': must be a finite number"),  # C13
    ("1e309 return", lambda t: re.sub(r"(?m)^(0,0,\d,\w+,\w+,)[^,]*", r"\g<1>1e309", t),
     "line 2: return = '1e309': must be a finite number"),
    ("not gzip", None, "metrics.csv.gz: cannot read it as a metrics file (not gzip"),  # D7
    ("another header", lambda t: "a,b,c\n" + t.split("\n", 1)[1], "not a metrics file"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("kind", "edit", "expected"), METRICS_EDITS, ids=[k for k, *_ in METRICS_EDITS]
)
def test_compare_refuses_a_broken_metrics_csv(
    kind: str,
    edit: Callable[[str], str] | None,
    expected: str,
    two_runs: tuple[Path, Path, Path],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A4, C13, D7: a torn row was a TypeError, nan and 1e309 went into the curves, a
    metrics.csv.gz that is not gzip named no file."""
    run = tmp_path / "run"
    shutil.copytree(two_runs[1], run)
    metrics = run / "metrics.csv"
    if edit is None:
        metrics.unlink()
        (run / "metrics.csv.gz").write_bytes(b"not gzip at all")
    else:
        metrics.write_text(edit(metrics.read_text()))
    refused(["compare", str(run), "--no-trace", "--out", str(tmp_path / "r")], expected, capsys,
            tmp_path)  # fmt: skip


@pytest.mark.parametrize(
    ("flag", "value", "expected"),
    [
        ("--timings", "a folder", "--timings {}: a folder, not a file"),  # D8
        ("--timings", "train 12 s\n", "line 1 'train 12 s' is not 'what was timed: N s'"),  # C14
        ("--timings", "train: 12 s\nreport: soon\n", "line 2 'report: soon'"),
        ("--trace-policy", "not a policy", "--trace-policy: policy file"),  # B10
    ],
)
def test_compare_checks_its_options_before_it_writes(
    flag: str,
    value: str,
    expected: str,
    an_evaluation: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """B10: compare wrote tables.csv before a bad --trace-policy or --timings failed it."""
    given = tmp_path / "given"
    if value == "a folder":
        given.mkdir()
    else:
        given.write_text(value)
    argv = ["compare", str(an_evaluation), flag, str(given), "--out", str(tmp_path / "r")]
    refused([*argv, *(["--no-trace"] if flag == "--timings" else [])],
            expected.format(given), capsys, tmp_path)  # fmt: skip


@pytest.mark.parametrize("change", ["seed", "scenario"])
def test_compare_refuses_to_pool_evaluations_of_other_settings(
    change: str, an_evaluation: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """C12: evaluations of one driver with another evaluation seed or scenario were pooled."""
    for name in ("a", "b"):
        shutil.copytree(an_evaluation, tmp_path / "evals" / name)
    settings = tmp_path / "evals" / "b" / "eval.toml"
    text = settings.read_text()
    if change == "seed":
        text = re.sub(r"(?m)^seed = 0$", "seed = 5", text)
    else:
        text = re.sub(r'(?m)^scenario = ".*"$', 'scenario = "/elsewhere/other.toml"', text)
    settings.write_text(text)
    refused(["compare", str(tmp_path / "evals"), "--no-trace", "--out", str(tmp_path / "r")],
            f"with another {'evaluation seed' if change == 'seed' else 'scenario'} would share "
            "one cell", capsys, tmp_path)  # fmt: skip


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ("deleted", "metrics.csv: no such file"),
        ("another header", "metrics.csv: not a metrics file"),
    ],
)
def test_a_resume_whose_metrics_csv_is_broken(
    change: str,
    expected: str,
    two_runs: tuple[Path, Path, Path],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """D2: a resume over a deleted or foreign metrics.csv said a raw errno or a wrong count."""
    scenario_file, exp, _ = two_runs
    run = tmp_path / "run"
    shutil.copytree(exp, run)
    (run / "run.lock").unlink(missing_ok=True)
    if change == "deleted":
        (run / "metrics.csv").unlink()
    else:
        (run / "metrics.csv").write_text("a,b,c\n1,2,3\n")
    argv = ["train", "--scenario", str(scenario_file), "--episodes", "3", "--eval-episodes",
            "0", "--no-progress", "--out", str(run), "--resume"]  # fmt: skip
    refused(argv, expected, capsys, tmp_path / "nothing")


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ("a broken snapshot", "policy file"),  # B7: evals.toml was left behind
        ("garbage index", "snapshots.csv: line 2 'garbage' is not 'episode,step,wall_s,file'"),
        ("another header", "snapshots.csv: not a snapshots index"),  # D1
        ("--no-ssm", "--no-ssm: --snapshots measures no surrogate safety measures"),  # C2
        ("--trust-pickle", "--trust-pickle: --snapshots tests the run's own policy files"),
    ],
)
def test_evaluate_snapshots_refusals_leave_the_run_as_it_was(
    change: str,
    expected: str,
    two_runs: tuple[Path, Path, Path],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    run = tmp_path / "run"
    shutil.copytree(two_runs[1], run)
    index = run / "snapshots.csv"
    flags: list[str] = []
    if change == "a broken snapshot":
        first = index.read_text().splitlines()[1].split(",")[-1]
        (run / first).write_text("not a policy")
    elif change == "garbage index":
        index.write_text("episode,step,wall_s,file\ngarbage\n")
    elif change == "another header":
        index.write_text("a,b\n1,2\n")
    else:
        flags = [change]
    argv = ["evaluate", "--snapshots", str(run), "--backend", "highway", "--episodes", "1",
            "--n-sv", "0", "--no-progress", *flags]  # fmt: skip
    refused(argv, expected, capsys, tmp_path)


def test_evaluate_snapshots_keys_its_results_by_network_and_traffic(
    two_runs: tuple[Path, Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """C2: --network, --traffic and --ego-arm were ignored with --snapshots."""
    run = tmp_path / "run"
    shutil.copytree(two_runs[1], run)
    other = tmp_path / "nets" / "other"
    shutil.copytree(ROOT / "networks" / "cross4", other)
    argv = ["evaluate", "--snapshots", str(run), "--backend", "highway", "--episodes", "1",
            "--n-sv", "0", "--no-progress"]  # fmt: skip
    assert main([*argv, "--network", str(other), "--traffic", "fixed"]) == 0
    made = (run / "evals.toml").read_text()
    assert 'network = "other"' in made
    capsys.readouterr()
    refused([*argv, "--traffic", "fixed"], "network = 'other' there, 'cross4' here", capsys,
            tmp_path)  # fmt: skip
    refused([*argv, "--network", str(other)], "made with other settings (scenario = ", capsys,
            tmp_path)  # fmt: skip
    assert (run / "evals.toml").read_text() == made


@pytest.mark.parametrize("trust_pickle", [False, True])
def test_an_sb3_zip_with_nan_weights(
    trust_pickle: bool, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """D4: an SB3 .zip with NaN weights was evaluated (every greedy action 0)."""
    sb3 = pytest.importorskip("stable_baselines3")
    from sumo_acl.envs.observation import observation_shape

    shape = observation_shape(load_scenario().observation)

    class Spaces(gym.Env[np.ndarray, np.int64]):
        observation_space = gym.spaces.Box(-np.inf, np.inf, shape, np.float32)
        action_space = gym.spaces.Discrete(5)

    model = sb3.PPO("MlpPolicy", Spaces(), n_steps=64, batch_size=64, device="cpu")
    with torch.no_grad():
        next(iter(model.policy.action_net.parameters()))[0, 0] = float("nan")
    model.save(tmp_path / "model.zip")
    argv = ["evaluate", "--policy", str(tmp_path / "model.zip"), "--episodes", "1", "--n-sv",
            "0", "--no-progress", "--out", str(tmp_path / "out"),
            *(["--trust-pickle"] if trust_pickle else [])]  # fmt: skip
    refused(argv, "model.zip: non-finite weights (NaN or inf) in action_net.weight", capsys,
            tmp_path)  # fmt: skip
