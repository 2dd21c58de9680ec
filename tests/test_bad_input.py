"""Bad input of every kind: one clear line, exit code 2, no traceback, no partial output."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sumo_acl
from sumo_acl.cli import main
from sumo_acl.envs.intersection import BackendMissingError


def run_cli(*argv: str) -> subprocess.CompletedProcess[str]:
    """The real command in a fresh process: what a user sees, tracebacks included."""
    code = "import sys; from sumo_acl.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run(
        [sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=120
    )


def assert_one_line_error(proc: subprocess.CompletedProcess[str], *expected: str) -> None:
    assert proc.returncode == 2, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("sumo-acl"), lines[0]
    assert "Traceback" not in proc.stderr
    for text in expected:
        assert text in lines[0], lines[0]


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["train", "--episodes", "x"], "argument --episodes: 'x' is not an integer"),
        (["train", "--episodes", "0"], "must be at least 1"),
        (["train", "--seed", "-1"], "must be in 0..4294967295"),
        (["train", "--envs", "0"], "must be 1..256"),
        (["train", "--envs", "100000"], "argument --envs/--workers: 100000: must be 1..256"),
        (["evaluate", "--driver", "keep", "--jobs", "257"], "argument --jobs: 257: must be 1..256"),
        (
            ["network", "family", "--count", "100000000", "--out", "f"],
            "argument --count: 100000000: must be 1..10000",
        ),
        (["network", "family", "--count", "0", "--out", "f"], "must be 1..10000"),
        (["train", "--method", "ppo"], "invalid choice: 'ppo'"),
        (["train", "--backend", "carla"], "invalid choice: 'carla'"),
        (["train", "--bogus"], "unrecognized arguments: --bogus"),
        (["network", "generate"], "the following arguments are required: --out"),
        (["network", "generate", "--lanes", "two", "--out", "x"], "'two'"),
        ([], "the following arguments are required: command"),
    ],
)
def test_bad_arguments_get_one_line(argv: list[str], expected: str) -> None:
    assert_one_line_error(run_cli(*argv), expected)


def scenario_with_network(tmp_path: Path, repo: Path, network: Path) -> Path:
    text = (repo / "scenarios" / "paper.toml").read_text()
    path = tmp_path / "scenario.toml"
    path.write_text(text.replace('dir = "../networks/cross4"', f'dir = "{network}"'))
    return path


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        # Torn by a crash: SUMO 1.28's reader segfaults on this one, so we check first.
        ("<net><edge id=", "junction.net.xml: not valid XML"),
        ("<routes/>", "junction.net.xml: root element <routes>, expected <net>"),
        # Well-formed, but SUMO 1.28 segfaults on an edge without lanes: checked first too.
        ('<net><edge id="S_in" from="a" to="b"/></net>', "not match spec.toml: edges E_in"),
    ],
)
def test_corrupt_network_file(tmp_path: Path, repo: Path, content: str, expected: str) -> None:
    network = tmp_path / "net"
    shutil.copytree(repo / "networks" / "cross4", network)
    (network / "junction.net.xml").write_text(content)
    scenario = scenario_with_network(tmp_path, repo, network)
    out = tmp_path / "run"
    proc = run_cli("train", "--scenario", str(scenario), "--episodes", "2", "--out", str(out))
    assert_one_line_error(proc, expected)
    assert not out.exists()  # nothing written for a run that could not start


@pytest.mark.parametrize("backend", ["sumo", "highway"])
@pytest.mark.parametrize(
    ("file", "pattern", "replacement", "expected"),
    [
        # Parses, but no movement is connected: SUMO 1.28 dies of SIGSEGV on it (rc 139),
        # highway-env's road builder of a KeyError; both are checked first.
        ("junction.net.xml", r"\s*<connection [^>]*/>", "",
         "no connection through the junction (with its internal lane) for the movements E_N,"),
        # One movement's internal lane gone (its connection's via names nothing).
        ("junction.net.xml", r'via=":C_4_0"', 'via=":C_404_0"', "for the movements E_N;"),
        ("junction.rou.xml", r'id="S_N" edges="S_in N_out"', 'id="S_N" edges="S_in"',
         "junction.rou.xml: the routes S_N are missing or not the movements' edges"),
    ],
)  # fmt: skip
def test_a_network_sumo_would_crash_on_is_refused_first(
    tmp_path: Path, repo: Path, backend: str, file: str, pattern: str, replacement: str,
    expected: str,
) -> None:  # fmt: skip
    network = tmp_path / "net"
    shutil.copytree(repo / "networks" / "cross4", network)
    path = network / file
    text = path.read_text()
    changed = re.sub(pattern, replacement, text)
    assert changed != text
    path.write_text(changed)
    out = tmp_path / "e"
    proc = run_cli("evaluate", "--driver", "keep", "--backend", backend, "--network", str(network),
                   "--episodes", "1", "--no-progress", "--out", str(out))  # fmt: skip
    assert_one_line_error(proc, expected)
    assert not out.exists()


def test_files_that_are_folders_or_nested_without_end(tmp_path: Path, repo: Path) -> None:
    network = tmp_path / "net"
    shutil.copytree(repo / "networks" / "cross4", network)
    (network / "junction.net.xml").unlink()
    (network / "junction.net.xml").mkdir()
    out = tmp_path / "e"
    proc = run_cli("evaluate", "--driver", "keep", "--network", str(network), "--episodes", "1",
                   "--no-progress", "--out", str(out))  # fmt: skip
    assert_one_line_error(proc, f"{network}: not a generated network (missing junction.net.xml)")
    folder = tmp_path / "scenario.toml"
    folder.mkdir()
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n")
    for path, expected in ((folder, "a folder, not a TOML file"), (deep, "nested too deeply")):
        proc = run_cli("train", "--scenario", str(path), "--episodes", "2", "--out", str(out))
        assert_one_line_error(proc, f"{path}: ", expected)
    assert not out.exists()


def test_missing_network_file(tmp_path: Path, repo: Path) -> None:
    network = tmp_path / "net"
    shutil.copytree(repo / "networks" / "cross4", network)
    (network / "junction.net.xml").unlink()
    scenario = scenario_with_network(tmp_path, repo, network)
    out = tmp_path / "run"
    proc = run_cli("train", "--scenario", str(scenario), "--episodes", "2", "--out", str(out))
    assert_one_line_error(proc, "junction.net.xml")
    assert not out.exists()


def test_scenario_file_that_is_not_toml(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[traffic\nn_sv_max = 6\n")
    assert_one_line_error(
        run_cli("train", "--scenario", str(bad), "--out", str(tmp_path / "r")), "not valid TOML"
    )
    assert_one_line_error(
        run_cli("train", "--scenario", str(tmp_path / "none.toml"), "--out", str(tmp_path / "r")),
        "no such file",
    )


def test_corrupt_checkpoint_on_resume(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    argv = ["train", "--episodes", "3", "--eval-episodes", "0", "--no-progress", "--out", str(out)]
    assert main(argv) == 0
    (out / "checkpoint.pt").write_bytes(b"\x00garbage")
    capsys.readouterr()
    assert main([*argv, "--resume"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("sumo-acl: error: checkpoint") and "unreadable" in err
    assert "\n" not in err


@pytest.mark.parametrize(
    ("module", "env_id", "install"),
    [
        ("highway_env", sumo_acl.HIGHWAY_ENV_ID, "pip install 'highway-env>=1.10'"),
        ("libsumo", sumo_acl.SUMO_ENV_ID, "pip install 'libsumo~=1.28.0'"),
    ],
)
def test_backend_not_installed(
    module: str, env_id: str, install: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    # None in sys.modules makes the import fail, as if the package were not installed. Its
    # submodules go too: an earlier test's import leaves them there, and `from pkg.sub import`
    # finds a loaded submodule without importing the package.
    for name in [m for m in sys.modules if m == module or m.startswith(module + ".")] + [module]:
        monkeypatch.setitem(sys.modules, name, None)
    for name in [m for m in sys.modules if m.startswith("sumo_acl.backends.")]:
        monkeypatch.delitem(sys.modules, name)
    with pytest.raises(BackendMissingError, match=re.escape(install)):
        gym.make(env_id)


def test_backend_not_installed_from_the_cli(tmp_path: Path) -> None:
    code = (
        "import sys; sys.modules['highway_env'] = None; from sumo_acl.cli import main; "
        "sys.exit(main(sys.argv[1:]))"
    )
    out = tmp_path / "run"
    proc = subprocess.run(
        [sys.executable, "-c", code, "train", "--backend", "highway", "--out", str(out)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert_one_line_error(proc, "needs highway-env", "pip install")
    assert not out.exists()


@pytest.fixture
def sumo_env() -> gym.Env:
    # Per test, not per module: an env left open would make the next in-process SUMO of any
    # other test in this module fail (libsumo: one simulation per process), in some orders.
    env = gym.make(sumo_acl.SUMO_ENV_ID)
    yield env
    env.close()


ANY = st.one_of(
    st.none(), st.booleans(), st.integers(-10, 20), st.floats(allow_nan=True),
    st.text(max_size=5), st.lists(st.integers(0, 4), max_size=3),
    st.sampled_from([np.int64(2), np.float32(1.0), np.array([1]), np.array(3), "left"]),
)  # fmt: skip


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    options=st.dictionaries(st.sampled_from(["n_sv", "task", "N_sv", "seed"]), ANY, max_size=3),
    action=ANY,
)
def test_fuzz_env_options_and_actions(sumo_env: gym.Env, options: dict, action: object) -> None:
    env = sumo_env.unwrapped  # the raw env: Gymnasium's checker would add its own errors
    try:
        env.reset(seed=0, options=options)
    except ValueError as err:
        assert "reset option" in str(err) and ("allowed" in str(err) or "must" in str(err))
        env.reset(seed=0)
    try:
        env.step(action)
    except ValueError as err:
        assert str(err).startswith("action ") and "allowed" in str(err)
        obs, *_ = env.step(1)  # the env is still usable after a refused action
        assert env.observation_space.contains(obs)
